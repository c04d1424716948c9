//! The family of laws (`sb_control::nearest::Nearest`): the first step picks the member
//! designed nearest to the estimate's component and that member runs every later step, whatever
//! the estimate does after; before the first step the default member tracks and stands in; a
//! non-finite component picks the default.

use sb_control::nearest::Nearest;
use sb_control::{Command, Law, Reference, Support};
use sb_model::{Input, State};

/// A member that commands its own number and tracks a reference with x[1] = its number.
#[derive(Clone, Copy)]
struct Member(f64);

impl Law<f64> for Member {
    fn step(&mut self, _x: &State<f64>, _r: &Reference<f64>) -> Command<f64> {
        let mut c = Command::safe();
        c.u = Input::new(self.0, 0.0);
        c.faults = Default::default();
        c
    }

    fn tracking(&self, r: &Reference<f64>) -> Reference<f64> {
        let mut t = *r;
        t.x[1] = self.0;
        t
    }

    fn support(&self) -> Support {
        if self.0 < 0.0 { Support::Floor } else { Support::Edge }
    }
}

fn at_alpha(alpha: f64) -> State<f64> {
    State::new(0.0, alpha, 0.0, 0.0, 0.0, 0.0)
}

fn family() -> Nearest<f64, Member, 5> {
    // Keys out of order: the nearest is found by value, not position.
    Nearest::new([Member(10.0), Member(11.0), Member(12.0), Member(13.0), Member(-14.0)], [2.80, 2.81, 2.82, 2.83, 2.79], 1, 2)
}

#[test]
fn the_first_step_picks_the_member_nearest_the_estimate_and_keeps_it() {
    let r = Reference { x: State::zeros(), u: Input::zeros() };
    let mut f = family();
    assert_eq!(f.chosen(), None);
    assert_eq!(f.tracking(&r).x[1], 12.0, "the default tracks before the first step");
    assert_eq!(f.support(), Support::Edge);
    assert_eq!(f.step(&at_alpha(2.7921), &r).u[0], -14.0);
    assert_eq!(f.chosen(), Some(4));
    assert_eq!(f.support(), Support::Floor);
    // Later estimates do not change the choice.
    assert_eq!(f.step(&at_alpha(2.8299), &r).u[0], -14.0);
    assert_eq!(f.tracking(&r).x[1], -14.0);
    let mut g = family();
    assert_eq!(g.step(&at_alpha(2.8149), &r).u[0], 11.0);
    let mut h = family();
    assert_eq!(h.step(&at_alpha(f64::NAN), &r).u[0], 12.0, "a non-finite estimate takes the default");
    // A non-finite key (the default's, here) is never the nearest.
    let mut nan_key = Nearest::new([Member(10.0), Member(11.0), Member(12.0)], [2.80, 2.81, f64::NAN], 1, 2);
    assert_eq!(nan_key.step(&at_alpha(2.812), &r).u[0], 11.0);
}
