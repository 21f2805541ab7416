//! The calendar queue pops exactly what the reference heap pops.

mod common;

use common::{Op, config, ops, run_both};
use edisks_events::{CalendarQueue, EventQueue, HeapQueue};
use proptest::prelude::*;

proptest! {
    #![proptest_config(config(256, 0x0ca1_e0da))]

    #[test]
    fn balanced_scripts(script in ops(10, 9, 2000)) {
        run_both(&mut CalendarQueue::new(), &mut HeapQueue::new(), &script)?;
    }
}

proptest! {
    #![proptest_config(config(64, 0x0b16_0ca1))]

    /// Push-heavy scripts reach a few thousand entries and several resizes.
    #[test]
    fn growing_scripts(script in ops(3, 1, 8000)) {
        run_both(&mut CalendarQueue::new(), &mut HeapQueue::new(), &script)?;
    }

    /// The same queue reused after a clear behaves like a fresh one.
    #[test]
    fn reuse_after_clear(first in ops(3, 1, 2000), second in ops(1, 1, 2000)) {
        let mut c = CalendarQueue::new();
        let mut h = HeapQueue::new();
        run_both(&mut c, &mut h, &first)?;
        c.clear();
        h.clear();
        run_both(&mut c, &mut h, &second)?;
        prop_assert!(c.is_empty());
    }
}

#[test]
fn scripts_can_be_empty_or_clear_only() {
    run_both(&mut CalendarQueue::new(), &mut HeapQueue::new(), &[]).unwrap();
    let script = [Op::Clear, Op::Pop, Op::Peek, Op::Clear];
    run_both(&mut CalendarQueue::new(), &mut HeapQueue::new(), &script).unwrap();
}
