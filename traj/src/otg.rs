//! The online loop: re-plan when the input changes, otherwise step along the stored trajectory.

use crate::error::{Field, TrajError};
use crate::input::{Input, State};
use crate::limits::check_value;
use crate::plan::calculate;
use crate::trajectory::Trajectory;

/// Result status of one [`Otg::update`] cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// The returned state lies before the end of the trajectory.
    Working,
    /// The returned state is at or after the end (the target is reached).
    Finished,
}

/// Online trajectory generator with a fixed cycle time (ruckig's `Ruckig::update`).
///
/// Each [`Otg::update`] compares the input with the previous one. If it differs in any field,
/// the trajectory is re-planned from `input.current`; otherwise the generator steps on along the
/// stored trajectory. After each cycle the generator records the returned state as the current
/// state of its stored input, so feeding the returned state back (ruckig's `pass_to_input`)
/// counts as "unchanged" and costs no re-planning, while a measured state that differs in any
/// bit triggers one. The returned state is the trajectory one cycle `dt` after the last
/// (re-)planning point, or one cycle further along it.
///
/// ```
/// use traj::{Input, Limits, Otg, State, Status};
/// let mut otg = Otg::new(0.01).unwrap();
/// let mut input = Input::velocity(State::default(), 5.0, 0.0, Limits::new(10.0, 2.0, 4.0));
/// let mut steps = 0;
/// loop {
///     let (status, state) = otg.update(&input).unwrap();
///     input.current = state;
///     steps += 1;
///     if status == Status::Finished {
///         break;
///     }
/// }
/// assert!((input.current.velocity - 5.0).abs() < 1e-8);
/// // Planned once, then stepped: 5 m/s at 2 m/s² (jerk 4 m/s³) takes 2.5 s + 0.5 s.
/// assert!(!otg.new_calculation());
/// assert!((otg.trajectory().unwrap().duration() - 3.0).abs() < 1e-12);
/// assert_eq!(steps, 300);
/// ```
#[derive(Debug, Clone)]
pub struct Otg {
    dt: f64,
    /// The input of the last planning (its current state advanced every cycle) and its plan.
    plan: Option<(Input, Trajectory)>,
    steps: u64,
    new_calculation: bool,
    jerk: f64,
}

impl Otg {
    /// A generator with cycle time `dt` (s) (finite and positive).
    pub fn new(dt: f64) -> Result<Self, TrajError> {
        check_value(Field::CycleTime, dt)?;
        if dt <= 0.0 {
            return Err(TrajError::NotPositive {
                field: Field::CycleTime,
                value: dt,
            });
        }
        Ok(Self {
            dt,
            plan: None,
            steps: 0,
            new_calculation: false,
            jerk: 0.0,
        })
    }

    /// The cycle time (s).
    pub fn cycle_time(&self) -> f64 {
        self.dt
    }

    /// One control cycle: re-plan if `input` changed, then advance by `dt`. Returns the status
    /// and the new state. Does not allocate. On error the stored trajectory is dropped and
    /// the next call re-plans.
    #[inline] // once per control cycle; mostly a comparison and one step along the plan
    pub fn update(&mut self, input: &Input) -> Result<(Status, State), TrajError> {
        // The stored plan is read and updated in place (it is a few hundred bytes; moving it out
        // and back each cycle cost more than stepping along it).
        let (stored, trajectory) = match &mut self.plan {
            Some(plan) if plan.0 == *input => {
                self.new_calculation = false;
                plan
            }
            _ => {
                self.plan = None;
                self.new_calculation = true;
                self.steps = 0;
                self.plan.insert((*input, calculate(input)?))
            }
        };
        self.steps += 1;
        let time = self.steps as f64 * self.dt;
        let (p, v, a, j) = trajectory.at_time(time);
        let state = State::new(p, v, a);
        stored.current = state;
        self.jerk = j;
        let status = if time >= trajectory.duration() {
            Status::Finished
        } else {
            Status::Working
        };
        Ok((status, state))
    }

    /// The trajectory being followed (after the first successful update).
    pub fn trajectory(&self) -> Option<&Trajectory> {
        self.plan.as_ref().map(|(_, t)| t)
    }

    /// Time since the trajectory was (re-)planned (s), at the last returned state.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// Jerk at the last returned state (m/s³).
    pub fn jerk(&self) -> f64 {
        self.jerk
    }

    /// `true` if the last update re-planned.
    pub fn new_calculation(&self) -> bool {
        self.new_calculation
    }

    /// Forgets the stored input and trajectory; the next update re-plans.
    pub fn reset(&mut self) {
        self.plan = None;
        self.steps = 0;
    }
}
