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
}

impl Curve {
    /// Every plot, in stacking order.
    pub const ALL: [Curve; 13] = [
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
    ];

    /// True for the plots of the rigid-body landing model, shown only for its runs.
    pub fn landing_only(self) -> bool {
        matches!(self, Curve::Attitude | Curve::SeatG | Curve::Clearance)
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
        )
    }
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
        }
    }
}

impl ViewSettings {
    /// Is this plot shown?
    pub fn shows(&self, curve: Curve) -> bool {
        self.curves.contains(&curve)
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
