//! Help windows: the model notes (what the simulation computes and where the paper's printed
//! text is corrected) and About.

use egui::{RichText, Ui};

/// The model notes, in sections of `(title, text)`.
const NOTES: &[(&str, &str)] = &[
    (
        "What is simulated",
        "One payload of mass m rides on one or more airbags and touches the ground at speed v1 (or after a free fall from a drop height). The state is the payload's height and velocity and, per bag, the mass of gas inside. It is integrated by an adaptive Dormand–Prince 5(4) method with events located on its dense output.\n\nAfter Hájek, Grim & Popela (2023), Implementation study of a passive safety feature in the rescue systems of small aircraft, with the corrections below.",
    ),
    (
        "Bag shapes",
        "Each bag's volume V(h) follows a constant-perimeter law: the fabric section keeps its length as it is squashed.\n• Box / vertical prism, footprint B: V = B·h.\n• Horizontal cylinder D × L: V = π·L·h·(2D − h)/4.\n• Semicylinder R × L on its flat side: section R·h·(1 + π/2) − h².\n• Pillow: discs with a half-torus edge (Pappus).\n• Table: your own (h, V) points, monotone cubic.\nThe force on the payload is (p − p_atm)·dV/dh, which keeps the gas work equal to the payload work. For the semicylinder and the pillow this is not the footprint (at full height the semicylinder's footprint is 0 but dV/dh = 0.571·R·L); the editor shows both.",
    ),
    (
        "Gas",
        "Ideal gas starting at ambient pressure (the paper's rig equalises before the drop). The gas left in a bag follows the isentrope p/ρ^γ = const; vented gas carries its enthalpy away.",
    ),
    (
        "Vents",
        "Orifice flow out of the bag once a vent is open and p > p_atm, with discharge coefficient c_D:\n• unchoked (p_atm/p > r*): dm/dt = c_D·A·p·√(2γ/((γ−1)·R·T)·(r^(2/γ) − r^((γ+1)/γ)));\n• choked: dm/dt = c_D·A·p·√(γ/(R·T))·(2/(γ+1))^((γ+1)/(2(γ−1))).\nr* = 0.528 for air (the paper prints 0.582, and inverts the regime sentence).\nA fixed vent of area A_fix bursts open at p_fix-open and stays open. A variable vent (spring lid, A_Amax) is held shut by a membrane until p_A-open; then its area is 0 at or below p_A-min, A_Amax at or above p_A-max, linear between. A lid that shuts and reopens while the bag still strokes is the paper's 'oscillation'.\nA hinged lid (dynamic) is a flap of area A, length L and mass m on a torsion spring k, held shut by a membrane until p_open: I·θ̈ = (p − p_atm)·A·L/2 − M₀ − k·θ − c·θ̇ with I = m·L²/3, preload M₀ = p_crack·A·L/2 and c = 2ζ√(k·I); the seat and the limit θ_max are stops (restitution e). Its open area is the curtain between flap and seat, capped at A, or proportional to θ. Its angle is part of the ODE, so it lags, overshoots and can flutter; as m → 0 with the matching spring it is the variable vent.",
    ),
    (
        "Discharge coefficient",
        "Perry (1949) thin-plate values for vents in fabric; the paper's Eq. (10), a cubic fit for a 20 mm plywood wall valid only for 0.91 ≤ p_kr/p_u ≤ 0.98 (the run warns outside); Browning (1963) c_D = 0.9 − 0.3·p_atm/p; or a constant.",
    ),
    (
        "End of stroke and criteria",
        "The paper never defines the end of the stroke; the workbench does: the payload stops (v = 0), reaches the bottom-out height, or the time limit is reached. The end reason is shown with every result.\nCriteria: n_max (15 g in the paper), |v_end| < 2 m/s (the paper prints v_z(end) < −2 m/s, but its Table 2 and its aim mean |v_end|), s_end < 0.1 m, and optionally a rebound speed, a time above a g level (15 g for 0.04 s) and n_min. In a pressure-only model n ≥ −1 g always, so the paper's n_min > −1.5 g cannot bind.",
    ),
    (
        "Other corrections",
        "• Impact speed: 12 m/s (section 1.10 and Table 2), not the Discussion's 15; m = 600 kg, initial height 1.1 m; W is the work the airbags did on the payload.\n• Table 1's row labels are rotated; the optimum sets of Table 2 lie on the grid only when they are read as p_A-open, p_fix-open, p_A-max, p_A-min, A_Amax, A_fix.\n• 'ID 2542' in section 2.4 is 2524.",
    ),
    (
        "Canopy after touch-down",
        "In a rigid-body landing the rescue canopy may still be inflated when the bags touch (Editor > Landing attitude and wind > Canopy after touch-down). It then drags the aircraft by its risers with the quasi-steady drag of the ground wind w relative to the riser attachment's velocity v, horizontal only: F = ½·ρ·C_D·S·φ·|w − v|·(w − v), with the canopy's share of its drag area φ = exp(−t/τ) as it collapses, and 0 after a riser release. The wind is the touch-down drift unless given: the aircraft drifted with it, so the pull starts at nothing and grows as friction slows the body. Riser high above the CG: a pull from behind tips the nose up. The editor shows the full pull at rest, ½·ρ·C_D·S·w², against the weight; the run gives the Canopy pull plot, the peak pull, the work it did on the body (in the energy books) and the release. The canopy's own mass, the risers' stretch and its swing round the aircraft are left out.",
    ),
    (
        "Using the workbench",
        "Every edit reruns the simulation; hover any parameter for what it does. Pin a run as a baseline to compare changes against it. Click or drag in a plot to move the time cursor; the side view follows. Box-zoom with the right mouse button, Ctrl+scroll to zoom, double-click to reset. Undo with Ctrl+Z, redo with Ctrl+Shift+Z or Ctrl+Y.\n\nHelp > Lessons has guided demonstrations for a class (View > Presentation mode makes everything large). File > Copy share link puts the design into a link; File > Open link… opens one.",
    ),
];

/// Shows the model notes.
pub fn notes_ui(ui: &mut Ui) {
    egui::ScrollArea::vertical()
        .max_height(520.0)
        .show(ui, |ui| {
            for (title, text) in NOTES {
                ui.label(RichText::new(*title).heading().size(16.0));
                ui.label(*text);
                ui.add_space(8.0);
            }
        });
}

/// Shows the About text.
pub fn about_ui(ui: &mut Ui) {
    ui.heading("Airbag Workbench");
    ui.label(format!("Version {}", env!("CARGO_PKG_VERSION")));
    ui.label("Design, simulate and compare vented impact-attenuation airbags for small-aircraft rescue systems.");
    ui.label("Physics: airbag_core, after Hájek, Grim & Popela (2023), with the corrections in the model notes.");
    ui.label("Built with egui, eframe and egui_plot. Licence: MIT OR Apache-2.0.");
}
