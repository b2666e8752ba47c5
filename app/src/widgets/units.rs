//! Display units and number formatting. The design stores SI values; plots may scale them.

use airbag_core::run::outputs::resolution;

/// A display unit: its symbol and the factor from the SI value to the displayed number.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    /// Symbol shown after numbers, e.g. `kPa`.
    pub symbol: &'static str,
    /// Displayed number = SI value × `scale`.
    pub scale: f64,
}

impl Unit {
    /// Metres.
    pub const M: Self = Self::si("m");
    /// Metres per second.
    pub const MPS: Self = Self::si("m/s");
    /// Standard gravities (the trace already stores g).
    pub const G: Self = Self::si("g");
    /// Kilopascals (from Pa).
    pub const KPA: Self = Self {
        symbol: "kPa",
        scale: 1e-3,
    };
    /// Square metres.
    pub const M2: Self = Self::si("m²");
    /// Cubic metres.
    pub const M3: Self = Self::si("m³");
    /// Kilograms per second.
    pub const KGPS: Self = Self::si("kg/s");
    /// Newtons.
    pub const N: Self = Self::si("N");
    /// Kilonewtons (from N).
    pub const KN: Self = Self {
        symbol: "kN",
        scale: 1e-3,
    };
    /// Kelvin.
    pub const K: Self = Self::si("K");
    /// Degrees (the trace already stores degrees).
    pub const DEG: Self = Self::si("°");
    /// Kilojoules (from J).
    pub const KJ: Self = Self {
        symbol: "kJ",
        scale: 1e-3,
    };

    /// Milliseconds (from s).
    pub const MS: Self = Self {
        symbol: "ms",
        scale: 1e3,
    };

    /// How a quantity in the SI unit `si` (as the output table writes it: `Pa`, `J`, `s`,
    /// `–`, ...) is shown: pressures in kPa, energies in kJ, times in ms, pure numbers
    /// without a symbol, the others as stored.
    pub fn of(si: &'static str) -> Self {
        match si {
            "Pa" => Self::KPA,
            "J" => Self::KJ,
            "s" => Self::MS,
            "–" | "-" => Self::si(""),
            other => Self::si(other),
        }
    }

    /// A unit shown as stored.
    pub const fn si(symbol: &'static str) -> Self {
        Self { symbol, scale: 1.0 }
    }

    /// The displayed number for an SI value.
    pub fn show(self, si: f64) -> f64 {
        si * self.scale
    }

    /// The SI unit of the quantity this unit shows (`Pa` for kPa), as the output table writes
    /// it.
    pub fn si_symbol(self) -> &'static str {
        match self.symbol {
            "kPa" => "Pa",
            "kJ" => "J",
            "kN" => "N",
            "ms" => "s",
            "" => "–",
            s => s,
        }
    }

    /// The value as shown: 0 when its magnitude is below the resolution of its unit (the
    /// output table's rule, [`resolution::of`]): rounding noise of a zero, such as the roll
    /// of a symmetric design or a bag's stroke at touch-down.
    pub fn clean(self, si: f64) -> f64 {
        if si.abs() < resolution::of(self.si_symbol()) {
            0.0
        } else {
            si
        }
    }

    /// `value unit` with a sensible number of significant digits (the value alone for a
    /// pure number; degrees without a space); rounding noise shows as 0 ([`Self::clean`]).
    pub fn format(self, si: f64) -> String {
        self.format_digits(si, 4)
    }

    /// [`Self::format`] with about `digits` significant digits.
    pub fn format_digits(self, si: f64, digits: usize) -> String {
        let x = format_sig(self.show(self.clean(si)), digits);
        match self.symbol {
            "" => x,
            "°" => format!("{x}°"),
            s => format!("{x} {s}"),
        }
    }
}

/// A number with about `digits` significant digits, without exponent for everyday magnitudes.
pub fn format_sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..=6).contains(&mag) {
        return format!("{:.*e}", digits.saturating_sub(1), x);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(format_sig(16.3604, 4), "16.36");
        assert_eq!(format_sig(12_000.0, 4), "12000");
        assert_eq!(format_sig(0.011, 3), "0.0110");
        assert_eq!(Unit::KPA.format(12_000.0), "12.00 kPa");
        assert_eq!(Unit::of("s").format(0.0123), "12.30 ms");
        assert_eq!(Unit::of("–").format(0.5), "0.5000");
        assert_eq!(Unit::of("m/s").format(-1.5), "-1.500 m/s");
        assert_eq!(Unit::DEG.format_digits(23.45, 3), "23.4°");
    }

    #[test]
    fn rounding_noise_shows_as_zero() {
        // Seen in the window: "Max roll 7.64e-18°", "stroke main 2.220e-16 m".
        assert_eq!(Unit::DEG.format(7.64e-18), "0°");
        assert_eq!(Unit::M.format(2.220e-16), "0 m");
        assert_eq!(Unit::M.format(-2.220e-16), "0 m");
        assert_eq!(Unit::MS.format(1e-19), "0 ms");
        // Values are values: a micrometre, a thousandth of a degree, a pascal.
        assert_eq!(Unit::M.format(1e-6), "1.000e-6 m");
        assert_eq!(Unit::DEG.format(1e-3), "0.001000°");
        assert_eq!(Unit::KPA.format(1.0), "0.001000 kPa");
    }
}
