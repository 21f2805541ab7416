//! Self-checks: overlaps, finiteness, ledgers.

use edisks_geometry::{Field, Vec2};

use crate::Audit;
use crate::Observer;
use crate::boundary::{Boundary, FLOOR_Y};
use crate::cells::Neighbour;
use crate::rules::CollisionRule;
use crate::system::System;

pub(crate) fn audit<F: Field, B: Boundary, C: CollisionRule, O: Observer>(
    s: &System<F, B, C, O>,
) -> Audit {
    let n = s.disks.len();
    let t = s.now;
    let mut r = Vec::with_capacity(n);
    let mut all_finite = t.is_finite() && s.origin.is_finite();
    for i in 0..n {
        let (ri, vi) = s.disks.at(&s.field, i, t);
        all_finite &= ri.x.is_finite() && ri.y.is_finite() && vi.x.is_finite() && vi.y.is_finite();
        r.push(ri);
    }
    let mut min_d2 = f64::INFINITY;
    let mut nb = [Neighbour {
        cell: 0,
        shift: Vec2::zeros(),
    }; 9];
    for i in 0..n as u32 {
        let k = s.grid.neighbours(s.disks.d[i as usize].cell, &mut nb);
        for nbr in &nb[..k] {
            let mut j = s.grid.head(nbr.cell);
            while j != u32::MAX {
                if j > i || (j == i && nbr.shift != Vec2::zeros()) {
                    let d = r[i as usize] - (r[j as usize] + nbr.shift);
                    min_d2 = min_d2.min(d.norm_squared());
                }
                j = s.disks.d[j as usize].next;
            }
        }
    }
    let floor_penetration = if B::PERIODIC_Y {
        0.0
    } else {
        r.iter()
            .map(|p| p.y - FLOOR_Y)
            .fold(f64::INFINITY, f64::min)
    };
    let (energy, momentum) = s.energy_momentum_at(t);
    let l = &s.ledger;
    let expected = l.initial_energy + l.floor_input + l.lid_input - l.dissipated;
    let scale = energy
        .abs()
        .max(l.initial_energy.abs())
        .max(l.floor_input.abs())
        .max(l.dissipated.abs())
        .max(f64::MIN_POSITIVE);
    let energy_ledger_error = (energy - expected).abs() / scale;
    let g_impulse = -(n as f64) * s.field.g() * (s.origin + t);
    let px = l.initial_momentum[0] + l.wall_impulse[0];
    let py = l.initial_momentum[1] + l.wall_impulse[1] + g_impulse;
    // Momentum's rounding errors pile up at the size of the speeds the run
    // has had, not of those it has now: a cooled gas keeps the error of its
    // hot start. sqrt(2 n E) bounds the sum of |v| at any energy E
    // (Cauchy-Schwarz), so the energy ledger's largest term gives the scale.
    let mut p_scale: f64 = (0..n).map(|i| s.disks.d[i].v.norm()).sum::<f64>();
    p_scale = p_scale
        .max((2.0 * n as f64 * scale).sqrt())
        .max(l.wall_impulse[0].abs() + l.wall_impulse[1].abs())
        .max(g_impulse.abs())
        .max(f64::MIN_POSITIVE);
    let momentum_ledger_error = ((momentum.x - px).abs() + (momentum.y - py).abs()) / p_scale;
    Audit {
        min_pair_distance: min_d2.sqrt(),
        all_finite,
        floor_penetration,
        energy,
        energy_ledger_error,
        momentum_ledger_error,
    }
}
