//! What the window shows: panels, plots and plot options (the View menu), saved with the session.

use serde::{Deserialize, Serialize};

/// One stacked plot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Curve {
    /// Payload height (= bag stroke) against time.
    Height,
    /// Payload velocity.
    Velocity,
    /// Payload acceleration in g, with the limit.
    Acceleration,
    /// Gauge pressure per bag, with the vents' opening pressures.
    Pressure,
    /// Open area per vent.
    VentArea,
    /// Mass flow per vent.
    MassFlow,
    /// Opening angle of each hinged lid (degrees), shown only for runs that have one.
    LidAngle,
    /// Total bag force on the payload.
    Force,
    /// Bag volume per bag.
    Volume,
    /// Gas temperature per bag.
    Temperature,
    /// Pitch and roll of a rigid-body landing (degrees).
    Attitude,
    /// Acceleration at each crew seat of a rigid-body landing, with the seat limit.
    SeatG,
    /// Height of each airframe point above the ground in a rigid-body landing.
    Clearance,
    /// The rescue canopy's pull after touch-down (N), shown only for runs with a canopy pull.
    CanopyPull,
}

impl Curve {
    /// Every plot, in stacking order.
    pub const ALL: [Curve; 14] = [
        Curve::Height,
        Curve::Velocity,
        Curve::Acceleration,
        Curve::Pressure,
        Curve::VentArea,
        Curve::MassFlow,
        Curve::LidAngle,
        Curve::Force,
        Curve::Volume,
        Curve::Temperature,
        Curve::Attitude,
        Curve::SeatG,
        Curve::Clearance,
        Curve::CanopyPull,
    ];

    /// True for the plots of the rigid-body landing model, shown only for its runs.
    pub fn landing_only(self) -> bool {
        matches!(
            self,
            Curve::Attitude | Curve::SeatG | Curve::Clearance | Curve::CanopyPull
        )
    }

    /// The plot's title.
    pub fn title(self) -> &'static str {
        match self {
            Curve::Height => "Height h",
            Curve::Velocity => "Velocity v",
            Curve::Acceleration => "Acceleration n",
            Curve::Pressure => "Gauge pressure p − p_atm",
            Curve::VentArea => "Vent open area",
            Curve::MassFlow => "Vent mass flow",
            Curve::LidAngle => "Lid angle (hinged lids)",
            Curve::Force => "Bag force on payload",
            Curve::Volume => "Bag volume",
            Curve::Temperature => "Gas temperature",
            Curve::Attitude => "Pitch and roll (rigid body)",
            Curve::SeatG => "Seat acceleration (rigid body)",
            Curve::Clearance => "Airframe clearance (rigid body)",
            Curve::CanopyPull => "Canopy pull (rigid body)",
        }
    }

    /// The short y-axis label.
    pub fn axis_label(self) -> &'static str {
        match self {
            Curve::Height => "height h",
            Curve::Velocity => "velocity v",
            Curve::Acceleration => "accel. n",
            Curve::Pressure => "p gauge",
            Curve::VentArea => "vent area",
            Curve::MassFlow => "vent flow",
            Curve::LidAngle => "lid angle",
            Curve::Force => "force F",
            Curve::Volume => "volume V",
            Curve::Temperature => "temp. T",
            Curve::Attitude => "attitude",
            Curve::SeatG => "seat n",
            Curve::Clearance => "clearance",
            Curve::CanopyPull => "pull F_c",
        }
    }

    /// Shown by default.
    pub fn default_visible(self) -> bool {
        matches!(
            self,
            Curve::Height
                | Curve::Velocity
                | Curve::Acceleration
                | Curve::Pressure
                | Curve::VentArea
                | Curve::MassFlow
                | Curve::LidAngle
                | Curve::Attitude
                | Curve::SeatG
                | Curve::Clearance
                | Curve::CanopyPull
        )
    }
}

/// The plots of the View menu before the canopy-pull plot came: the plots a session saved
/// without [`ViewSettings::offered`] chose its shown plots from.
const BEFORE_CANOPY: &[Curve] = Curve::ALL.split_at(13).0;

fn before_canopy() -> Vec<Curve> {
    BEFORE_CANOPY.to_vec()
}

/// Panels, plots and plot options.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ViewSettings {
    /// The design editor on the left.
    pub editor: bool,
    /// The results panel on the right.
    pub results: bool,
    /// The side-view animation (top of the results panel).
    pub animation: bool,
    /// Plots shown, in [`Curve::ALL`] order.
    pub curves: Vec<Curve>,
    /// Vertical markers for vent bursts, lid events and the end of stroke.
    pub event_markers: bool,
    /// Horizontal lines for limits and vent opening pressures.
    pub limit_lines: bool,
    /// The pinned baselines' curves.
    pub baselines: bool,
    /// The legend in each plot.
    pub legend: bool,
    /// Dark theme.
    pub dark: bool,
    /// Presentation mode: everything zoomed for a projector.
    pub presentation: bool,
    /// The plots `curves` was chosen from: a plot the app has gained since is not in it, and
    /// [`Self::upgraded`] shows it if it is shown by default. Default for a session saved
    /// before this list was kept: the plots before the canopy pull.
    #[serde(default = "before_canopy")]
    pub offered: Vec<Curve>,
}

impl Default for ViewSettings {
    fn default() -> Self {
        Self {
            editor: true,
            results: true,
            animation: true,
            curves: Curve::ALL
                .into_iter()
                .filter(|c| c.default_visible())
                .collect(),
            event_markers: true,
            limit_lines: true,
            baselines: true,
            legend: true,
            dark: true,
            presentation: false,
            offered: Curve::ALL.to_vec(),
        }
    }
}

impl ViewSettings {
    /// Is this plot shown?
    pub fn shows(&self, curve: Curve) -> bool {
        self.curves.contains(&curve)
    }

    /// The settings with every plot added to the app since they were saved (not in
    /// [`Self::offered`]) shown if it is by default, and every plot offered.
    pub fn upgraded(mut self) -> Self {
        for c in Curve::ALL {
            if !self.offered.contains(&c) && c.default_visible() {
                self.set_shown(c, true);
            }
        }
        self.offered = Curve::ALL.to_vec();
        self
    }

    /// Shows or hides a plot, keeping the stacking order.
    pub fn set_shown(&mut self, curve: Curve, on: bool) {
        self.curves.retain(|c| *c != curve);
        if on {
            self.curves.push(curve);
            self.curves
                .sort_by_key(|c| Curve::ALL.iter().position(|a| a == c).unwrap_or(usize::MAX));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_session_saved_before_the_canopy_plot_loads_and_gains_it() {
        // The view of an older session: no `offered`, the canopy pull not among its plots,
        // the clearance plot hidden by the user.
        let old =
            "(editor: true, results: false, curves: [Height, Acceleration, SeatG], dark: false)";
        let v: ViewSettings = ron::from_str(old).expect("an old view loads");
        assert!(!v.results && !v.dark && v.animation);
        assert!(!v.shows(Curve::CanopyPull));
        let v = v.upgraded();
        assert_eq!(
            v.curves,
            [
                Curve::Height,
                Curve::Acceleration,
                Curve::SeatG,
                Curve::CanopyPull
            ],
            "the new plot is shown, the ones hidden stay hidden"
        );
        // Saved again, it keeps the user's choice: hiding the canopy plot sticks.
        let mut v = v;
        v.set_shown(Curve::CanopyPull, false);
        let again: ViewSettings = ron::from_str(&ron::to_string(&v).unwrap()).unwrap();
        assert_eq!(again.clone().upgraded(), v);
        assert_eq!(ViewSettings::default().upgraded(), ViewSettings::default());
    }
}
