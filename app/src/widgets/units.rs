//! Display units and number formatting. The design stores SI values; plots may scale them.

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

    /// A unit shown as stored.
    pub const fn si(symbol: &'static str) -> Self {
        Self { symbol, scale: 1.0 }
    }

    /// The displayed number for an SI value.
    pub fn show(self, si: f64) -> f64 {
        si * self.scale
    }

    /// `value unit` with a sensible number of significant digits.
    pub fn format(self, si: f64) -> String {
        format!("{} {}", format_sig(self.show(si), 4), self.symbol)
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
    }
}
