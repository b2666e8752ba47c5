//! Guided demonstrations for a class (Help ▸ Lessons): each a short text, a design built from a
//! built-in preset, and steps that each set one parameter, so the plots and the side view
//! show what that parameter does. A step is an ordinary undoable edit of the design.

use crate::state::Tool;
use airbag_core::Design;
use airbag_core::document::param::{self, ParamPath, Split};
use airbag_core::document::presets;

/// One step of a lesson: set one parameter and say what to look at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// What to look for once the step is applied.
    pub caption: &'static str,
    /// The parameter path (`airbag params` lists them).
    pub path: &'static str,
    /// Its value (SI).
    pub value: f64,
}

/// A guided demonstration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lesson {
    /// Its title.
    pub title: &'static str,
    /// What it shows, read before the first step.
    pub text: &'static str,
    /// The built-in preset it starts from.
    pub preset: &'static str,
    /// The design's name while the lesson runs.
    pub name: &'static str,
    /// Parameters set on the preset before the first step.
    pub setup: &'static [(&'static str, f64)],
    /// The steps, in order.
    pub steps: &'static [Step],
    /// A tool window the lesson opens with the design.
    pub tool: Option<Tool>,
    /// Run on past the first stop (`solver.run_past_stop`), so a bounce is simulated and its
    /// speed reported as the rebound.
    pub past_stop: bool,
}

const LEE: &str = "lee-1991-box.ron";
const VENT_AREA: &str = "bags[*].vents[*].area_m2";
const VENT_OPEN: &str = "bags[*].vents[*].open_pressure_pa";
const SPEED: &str = "impact.speed_mps";

/// Every lesson, in teaching order.
pub const LESSONS: &[Lesson] = &[
    Lesson {
        title: "A sealed bag bounces",
        text: "A box airbag (Lee et al. 1991: 630 kg on a 2.4 × 1.2 × 1.2 m bag) with its vent held shut. The gas is a spring: it stores the impact energy while the bag is squashed and gives it all back. Watch the velocity plot cross zero and the payload leave the ground again: the rebound speed in the results is almost the impact speed.",
        preset: LEE,
        name: "Lesson: a sealed bag",
        setup: &[(VENT_OPEN, 400_000.0)],
        steps: &[
            Step {
                caption: "A slow touch-down, 4 m/s: the bag squashes a little and throws the payload back up at nearly 4 m/s.",
                path: SPEED,
                value: 4.0,
            },
            Step {
                caption: "The box test's 6.4 m/s: the peak pressure and g rise, and so does the rebound; the work W done on the payload is given back.",
                path: SPEED,
                value: 6.4,
            },
            Step {
                caption: "9 m/s: twice the energy of 6.4 m/s. The spring is stiffer the more it is squashed (p·V^γ stays constant), so the peak g grows faster than the speed.",
                path: SPEED,
                value: 9.0,
            },
        ],
        tool: None,
        past_stop: true,
    },
    Lesson {
        title: "A vent turns the bounce into work",
        text: "The same box at 6.4 m/s, now with a vent that is open from the start. Gas that leaves through the vent carries its energy away: the bag pushes back with less than it was pushed with, and the bounce becomes work absorbed. Watch the rebound speed shrink and the W / ideal absorber ratio grow as the vent opens up.",
        preset: LEE,
        name: "Lesson: a vent absorbs",
        setup: &[(VENT_AREA, 0.005)],
        steps: &[
            Step {
                caption: "A pin-hole (0.005 m²): almost sealed, the payload bounces off at 6.0 of its 6.4 m/s.",
                path: VENT_AREA,
                value: 0.005,
            },
            Step {
                caption: "0.02 m²: the mass-flow plot shows gas leaving; the pressure peak is lower and the rebound 4.8 m/s.",
                path: VENT_AREA,
                value: 0.02,
            },
            Step {
                caption: "0.05 m²: the rebound is down to 2.8 m/s and the peak g from 18 to 13 g.",
                path: VENT_AREA,
                value: 0.05,
            },
            Step {
                caption: "0.08 m²: the payload hardly bounces (1.0 m/s): the vented gas took the energy the bag would have given back.",
                path: VENT_AREA,
                value: 0.08,
            },
        ],
        tool: None,
        past_stop: true,
    },
    Lesson {
        title: "Too big a vent bottoms out",
        text: "More vent is not always better. If the gas leaves faster than the bag is squashed, the pressure never builds up, the payload is hardly slowed, and it reaches the ground still moving: the stroke ends at the bottom-out height with a hard hit. Watch the height plot reach the bottom and the end reason in the results.",
        preset: LEE,
        name: "Lesson: too big a vent",
        setup: &[(VENT_AREA, 0.08)],
        steps: &[
            Step {
                caption: "0.08 m²: the payload stops 0.86 m above the ground at under 11 g.",
                path: VENT_AREA,
                value: 0.08,
            },
            Step {
                caption: "0.129 m², the published box: the pressure peaks at 18 kPa, too little to stop 630 kg: the bag is squashed to the bottom-out height with the payload still moving at 1.6 m/s.",
                path: VENT_AREA,
                value: 0.129,
            },
            Step {
                caption: "0.3 m²: the peak pressure is only 6 kPa; the payload reaches the bottom at 4.3 m/s of its 6.4 m/s. A low g peak is no use when the stroke runs out.",
                path: VENT_AREA,
                value: 0.3,
            },
        ],
        tool: None,
        past_stop: true,
    },
    Lesson {
        title: "Choked and unchoked flow",
        text: "Gas leaves a vent faster the higher the pressure inside, until the pressure outside is less than 0.528 of the pressure inside (for air): then the flow in the vent is sonic, 'choked', and grows only in proportion to the pressure. At sea level that is above about 90 kPa gauge. A small vent and a fast impact push the box past it: watch the pressure plot cross the limit line and the mass flow change its slope.",
        preset: LEE,
        name: "Lesson: choked flow",
        setup: &[(VENT_AREA, 0.02)],
        steps: &[
            Step {
                caption: "6.4 m/s on a 0.02 m² vent: the peak is 37 kPa gauge, well below choking: the vent runs subsonic.",
                path: SPEED,
                value: 6.4,
            },
            Step {
                caption: "12 m/s: the peak, 85 kPa gauge, is just below the choking pressure.",
                path: SPEED,
                value: 12.0,
            },
            Step {
                caption: "18 m/s: the pressure passes 90 kPa gauge (157 kPa at the peak): the vent is choked around the peak, where the mass flow grows only in proportion to the pressure.",
                path: SPEED,
                value: 18.0,
            },
        ],
        tool: None,
        past_stop: false,
    },
    Lesson {
        title: "Why the paper searched 2592 vent sets",
        text: "The TL Stream's bags have two vents each: a burst vent and a spring lid, six numbers in all. The criteria pull against each other: vent early and wide and the stroke runs out (s_end), vent late and the g peak goes up (n_max), shut the lid too soon and the payload bounces (|v_end|). The paper tried every combination on a grid of 2592 sets. Here one of them, the lid's opening pressure p_A-open, is moved while the other five stay at set 2524: watch the checks in the results flip. Tools > Sweep… runs the whole grid (its built-in spec “TL Stream Table 1 (2592)”, or presets/tl-stream-sweep.ron).",
        preset: "tl-stream.ron",
        name: "Lesson: the vent search",
        setup: &[],
        steps: &[
            Step {
                caption: "Lid opens at 6 kPa: gas leaves early, the pressure peak is lower (9.4 kPa); all checks pass at 14.0 g.",
                path: "bags[*].vents[lid].open_pressure_pa",
                value: 6_000.0,
            },
            Step {
                caption: "Lid opens at 12 kPa (set 2524): 13.4 g, still a pass.",
                path: "bags[*].vents[lid].open_pressure_pa",
                value: 12_000.0,
            },
            Step {
                caption: "Lid opens at 16 kPa: the pressure, and the g peak (15.9 g), climb before the lid lets gas out: n_max fails.",
                path: "bags[*].vents[lid].open_pressure_pa",
                value: 16_000.0,
            },
            Step {
                caption: "Lid opens at 20 kPa: 21.7 g. One number of six moved, and the design went from a pass to a clear fail: hence a search of the whole grid.",
                path: "bags[*].vents[lid].open_pressure_pa",
                value: 20_000.0,
            },
        ],
        tool: None,
        past_stop: false,
    },
    Lesson {
        title: "The rescue envelope",
        text: "An airbag under a rescue parachute is for the case when the canopy has not slowed the aircraft to its descent speed yet: pulled low, the aircraft hits the ground faster. The faster the airbag lets it land, the lower the handle may be pulled. The rescue envelope window compares the minimum activation height with and without the airbag; the survivable speed with the airbag is the design's impact speed here. Watch the heights in the window as the design is asked to take faster impacts (and the g peak on the plots rise).",
        preset: "tl-stream.ron",
        name: "Lesson: the rescue envelope",
        setup: &[],
        steps: &[
            Step {
                caption: "The airbag takes 8 m/s (11 g): it helps only a little above the canopy's descent speed.",
                path: SPEED,
                value: 8.0,
            },
            Step {
                caption: "12 m/s, the TL Stream's design speed (section 1.10): 13.4 g, a pass.",
                path: SPEED,
                value: 12.0,
            },
            Step {
                caption: "15 m/s: the handle can be pulled lower still, but the bags must take 56 % more energy than at 12 m/s: 18.9 g, n_max and the time above 15 g fail.",
                path: SPEED,
                value: 15.0,
            },
        ],
        tool: Some(Tool::Budget),
        past_stop: false,
    },
];

/// Sets `path` to `value` in `design`; `false` when the path is malformed or selects nothing.
pub fn set(design: &mut Design, path: &str, value: f64) -> bool {
    ParamPath::parse(path).is_ok_and(|p| param::set(design, &p, value, Split::Each) > 0)
}

/// The parameter `path`'s (first) value in `design`.
pub fn get(design: &Design, path: &str) -> Option<f64> {
    let p = ParamPath::parse(path).ok()?;
    param::get(design, &p, Split::Each)
}

impl Lesson {
    /// The design the lesson starts on: its preset with its setup applied.
    pub fn design(&self) -> Design {
        let mut d = presets::preset(self.preset)
            .and_then(Result::ok)
            .unwrap_or_default();
        d.name = self.name.to_owned();
        if self.past_stop {
            d.solver.run_past_stop = true;
        }
        for (path, value) in self.setup {
            set(&mut d, path, *value);
        }
        d
    }

    /// `design` with step `step` applied (unchanged when there is no such step).
    pub fn apply(&self, step: usize, design: &Design) -> Design {
        let mut d = design.clone();
        if let Some(s) = self.steps.get(step) {
            set(&mut d, s.path, s.value);
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_lesson_starts_valid_and_every_step_sets_its_parameter() {
        assert!(LESSONS.len() >= 6);
        for lesson in LESSONS {
            let mut d = lesson.design();
            assert!(d.validate().is_ok(), "{}", lesson.title);
            for (path, value) in lesson.setup {
                assert_eq!(get(&d, path), Some(*value), "{}: {path}", lesson.title);
            }
            for (k, step) in lesson.steps.iter().enumerate() {
                d = lesson.apply(k, &d);
                assert_eq!(get(&d, step.path), Some(step.value), "{}", lesson.title);
                assert!(d.validate().is_ok(), "{} step {k}", lesson.title);
            }
        }
    }
}
