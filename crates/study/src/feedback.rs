//! The feedback time of the particle current in CP (Sec. III.F, Fig. 13),
//! ours: the paper says the current "take[s] positive value" over short
//! times, "fluctuate[s] around zero in a long time scale", and that "the
//! feedback time scale of the current becomes longer when Λ is near the
//! critical point", without defining that time. We read it from the
//! autocorrelation of the band's j_x(t) as sampled (`current.csv`): its
//! first zero (the time over which the current keeps its sign on average),
//! with its 1/e time and its integral to that zero beside it, and
//! jackknife errors over segments of the run.

use edisks_observables::{CorrelationTimes, correlation_times};

use crate::points_data::Group;
use crate::table::Table;

/// Segments of the jackknife: a run of 10^5 τ at Λ = 175.4 gives segments
/// of ~14,000 τ, about twice the first zero there.
const SEGMENTS: usize = 8;

/// The correlation times of j_x in the first replica's `current.csv`, if
/// it has one with a uniform sampling grid.
pub fn current_times(g: &Group) -> Option<CorrelationTimes> {
    let t = Table::read_opt(&g.first().dir.join("current.csv"))?;
    let time = t.col("time")?;
    let jx = t.col("j_x")?;
    let dt = *time.get(1)? - time[0];
    // Lags to a quarter of the run: beyond that the estimate rests on too
    // few products to say where it crosses zero.
    correlation_times(&jx, dt, SEGMENTS, jx.len() / 4)
}
