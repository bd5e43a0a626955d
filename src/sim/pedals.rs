//! Counting the driver's crossings between throttle and brake.
//!
//! A crossing is a change from a pressed throttle to a pressed brake or back, with either pedal
//! or none in between. A driver changes pedals a few times a lap (before a turn, on a descent);
//! hundreds of crossings mean the speed loop is chattering, which the recording cannot show:
//! sampled at 50 Hz, a chatter at the driver's 50 Hz Nyquist rate looks like one steady pedal
//! (see `drivers/src/pid.rs` for the case that was found that way).

use drivers::Controls;

/// A pedal above this counts as pressed (2 % of travel: below any deliberate application).
pub const PEDAL_PRESSED: f64 = 0.02;

/// Running count of throttle/brake crossings.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PedalCrossings {
    /// +1 throttle, -1 brake: the last pedal found pressed (0 before any).
    last: i8,
    /// Crossings so far.
    pub count: usize,
}

impl PedalCrossings {
    /// Takes the controls of one driver update.
    #[inline]
    pub fn update(&mut self, c: Controls) {
        let pedal = if c.throttle > PEDAL_PRESSED {
            1
        } else if c.brake > PEDAL_PRESSED {
            -1
        } else {
            return;
        };
        if self.last != 0 && pedal != self.last {
            self.count += 1;
        }
        self.last = pedal;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(throttle: f64, brake: f64) -> Controls {
        Controls {
            throttle,
            brake,
            steer: 0.0,
        }
    }

    #[test]
    fn counts_changes_of_pedal_not_releases() {
        let mut p = PedalCrossings::default();
        // throttle, coast, throttle again: no crossing; then brake (1), coast, throttle (2)
        for u in [
            c(0.5, 0.0),
            c(0.0, 0.0),
            c(0.3, 0.0),
            c(0.0, 0.4),
            c(0.0, 0.0),
            c(0.2, 0.0),
        ] {
            p.update(u);
        }
        assert_eq!(p.count, 2);
        // a touch below the threshold is not a press
        p.update(c(0.0, PEDAL_PRESSED / 2.0));
        assert_eq!(p.count, 2);
    }

    #[test]
    fn alternating_every_update_counts_every_update() {
        let mut p = PedalCrossings::default();
        for k in 0..100 {
            p.update(if k % 2 == 0 { c(1.0, 0.0) } else { c(0.0, 0.7) });
        }
        assert_eq!(p.count, 99);
    }
}
