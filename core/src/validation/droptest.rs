//! Measured drop tests: CSV import with a column mapping and units, and alignment of the
//! measured time to the simulated impact.
//!
//! The paper's authors dropped a rig and compared it with the model (Hájek, Grim & Popela 2023,
//! sections 1.7 and 2.3, Fig. 7): a data logger recorded pressure, a triaxial accelerometer and
//! the lid's position at 5000 Hz. A [`DropTest`] is such a record in SI units:
//! - time (s), on the logger's clock until [`align`] shifts it to the simulation's
//!   (`t = 0` at touch-down);
//! - gauge pressure in the bag (Pa);
//! - payload acceleration (m/s², up positive, i.e. deceleration of the fall positive, as the
//!   simulation's trace; free fall is −9.81 m/s²);
//! - displacement: the payload's travel down since touch-down, the stroke (m, down positive;
//!   the simulation's `h0 − h`);
//! - lid position: the variable vent's opening as a fraction of full open (–, 0 shut, 1 open).
//!
//! Units are converted once, here, at the import edge; everything after is SI.

use crate::document::validate::fmt_value;
use crate::physics::atmosphere::STANDARD_GRAVITY;
use crate::validation::cfc::{Cfc, CfcError};
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// What a measured column holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Quantity {
    /// Time (s).
    Time,
    /// Gauge pressure in the bag (Pa).
    Pressure,
    /// Payload acceleration, up positive (m/s²).
    Acceleration,
    /// Payload travel down since touch-down, the stroke (m).
    Displacement,
    /// Variable-vent lid opening as a fraction of full open (–).
    LidPosition,
}

impl Quantity {
    /// The measured channels (everything but time), in report order.
    pub const CHANNELS: [Quantity; 4] = [
        Quantity::Pressure,
        Quantity::Acceleration,
        Quantity::Displacement,
        Quantity::LidPosition,
    ];

    /// Snake-case key used in JSON.
    pub fn key(self) -> &'static str {
        match self {
            Quantity::Time => "time",
            Quantity::Pressure => "pressure",
            Quantity::Acceleration => "acceleration",
            Quantity::Displacement => "displacement",
            Quantity::LidPosition => "lid_position",
        }
    }

    /// A label for people.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::Time => "time",
            Quantity::Pressure => "gauge pressure",
            Quantity::Acceleration => "acceleration",
            Quantity::Displacement => "displacement (stroke)",
            Quantity::LidPosition => "lid position",
        }
    }

    /// The SI unit the quantity is held in.
    pub fn si_unit(self) -> &'static str {
        match self {
            Quantity::Time => "s",
            Quantity::Pressure => "Pa",
            Quantity::Acceleration => "m/s^2",
            Quantity::Displacement => "m",
            Quantity::LidPosition => "-",
        }
    }
}

impl std::fmt::Display for Quantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.label())
    }
}

/// A unit a measured column may be given in. Each converts to SI by a factor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Unit {
    /// Second (s).
    Second,
    /// Millisecond (ms) = 1e-3 s.
    Millisecond,
    /// Microsecond (us, µs) = 1e-6 s.
    Microsecond,
    /// Pascal (Pa).
    Pascal,
    /// Hectopascal (hPa) = 100 Pa.
    Hectopascal,
    /// Kilopascal (kPa) = 1000 Pa.
    Kilopascal,
    /// Megapascal (MPa) = 1e6 Pa.
    Megapascal,
    /// Millibar (mbar) = 100 Pa.
    Millibar,
    /// Bar (bar) = 1e5 Pa.
    Bar,
    /// Pound-force per square inch (psi, psig) = 6894.757 Pa (NIST SP 811, B.8).
    Psi,
    /// Standard gravity (g) = 9.806 65 m/s² (CGPM 1901).
    StandardGravity,
    /// Metre per second squared (m/s², m/s^2, m/s2).
    MetrePerSecondSquared,
    /// Foot per second squared (ft/s²) = 0.3048 m/s².
    FootPerSecondSquared,
    /// Metre (m).
    Metre,
    /// Centimetre (cm) = 0.01 m.
    Centimetre,
    /// Millimetre (mm) = 0.001 m.
    Millimetre,
    /// Inch (in) = 0.0254 m.
    Inch,
    /// Foot (ft) = 0.3048 m.
    Foot,
    /// A fraction (-, 1, frac): 1 is fully open.
    Fraction,
    /// Percent (%): 100 is fully open.
    Percent,
}

/// psi in pascals: 1 lbf/in² = 4.448 221 615 260 5 N / (0.0254 m)² (NIST SP 811, B.8).
pub const PSI_PA: f64 = 6_894.757_293_168_361;

impl Unit {
    /// Every unit, for listing in messages and GUIs.
    pub const ALL: [Unit; 20] = [
        Unit::Second,
        Unit::Millisecond,
        Unit::Microsecond,
        Unit::Pascal,
        Unit::Hectopascal,
        Unit::Kilopascal,
        Unit::Megapascal,
        Unit::Millibar,
        Unit::Bar,
        Unit::Psi,
        Unit::StandardGravity,
        Unit::MetrePerSecondSquared,
        Unit::FootPerSecondSquared,
        Unit::Metre,
        Unit::Centimetre,
        Unit::Millimetre,
        Unit::Inch,
        Unit::Foot,
        Unit::Fraction,
        Unit::Percent,
    ];

    /// Parses a unit symbol, case-insensitively, ignoring spaces: `s`, `ms`, `us`/`µs`, `Pa`,
    /// `hPa`, `kPa`, `MPa`, `mbar`, `bar`, `psi`/`psig`, `g`, `m/s²`/`m/s^2`/`m/s2`/`m s-2`,
    /// `ft/s²`, `m`, `cm`, `mm`, `in`, `ft`, `-`/`1`/`frac`/`fraction`, `%`/`percent`.
    pub fn parse(text: &str) -> Option<Unit> {
        let t: String = text
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect::<String>()
            .to_lowercase()
            .replace('²', "^2")
            .replace('μ', "µ");
        let u = match t.as_str() {
            "s" | "sec" | "second" | "seconds" => Unit::Second,
            "ms" | "msec" | "millisecond" | "milliseconds" => Unit::Millisecond,
            "us" | "µs" | "microsecond" | "microseconds" => Unit::Microsecond,
            "pa" | "pascal" => Unit::Pascal,
            "hpa" => Unit::Hectopascal,
            "kpa" => Unit::Kilopascal,
            "mpa" => Unit::Megapascal,
            "mbar" => Unit::Millibar,
            "bar" => Unit::Bar,
            "psi" | "psig" => Unit::Psi,
            "g" | "g0" | "gn" => Unit::StandardGravity,
            "m/s^2" | "m/s2" | "ms-2" | "m·s-2" | "m*s^-2" | "mps2" => Unit::MetrePerSecondSquared,
            "ft/s^2" | "ft/s2" | "fps2" => Unit::FootPerSecondSquared,
            "m" | "metre" | "meter" => Unit::Metre,
            "cm" => Unit::Centimetre,
            "mm" => Unit::Millimetre,
            "in" | "inch" | "\"" => Unit::Inch,
            "ft" | "foot" | "feet" => Unit::Foot,
            "-" | "1" | "frac" | "fraction" => Unit::Fraction,
            "%" | "percent" | "pct" => Unit::Percent,
            _ => return None,
        };
        Some(u)
    }

    /// The unit's symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Second => "s",
            Unit::Millisecond => "ms",
            Unit::Microsecond => "us",
            Unit::Pascal => "Pa",
            Unit::Hectopascal => "hPa",
            Unit::Kilopascal => "kPa",
            Unit::Megapascal => "MPa",
            Unit::Millibar => "mbar",
            Unit::Bar => "bar",
            Unit::Psi => "psi",
            Unit::StandardGravity => "g",
            Unit::MetrePerSecondSquared => "m/s^2",
            Unit::FootPerSecondSquared => "ft/s^2",
            Unit::Metre => "m",
            Unit::Centimetre => "cm",
            Unit::Millimetre => "mm",
            Unit::Inch => "in",
            Unit::Foot => "ft",
            Unit::Fraction => "-",
            Unit::Percent => "%",
        }
    }

    /// What the unit measures.
    pub fn quantity(self) -> Quantity {
        match self {
            Unit::Second | Unit::Millisecond | Unit::Microsecond => Quantity::Time,
            Unit::Pascal
            | Unit::Hectopascal
            | Unit::Kilopascal
            | Unit::Megapascal
            | Unit::Millibar
            | Unit::Bar
            | Unit::Psi => Quantity::Pressure,
            Unit::StandardGravity | Unit::MetrePerSecondSquared | Unit::FootPerSecondSquared => {
                Quantity::Acceleration
            }
            Unit::Metre | Unit::Centimetre | Unit::Millimetre | Unit::Inch | Unit::Foot => {
                Quantity::Displacement
            }
            Unit::Fraction | Unit::Percent => Quantity::LidPosition,
        }
    }

    /// The factor to SI: `x_SI = factor·x` (s, Pa, m/s², m, –). Sources: SI prefixes; psi,
    /// inch and foot after NIST SP 811 (1 in = 0.0254 m exactly, 1 lbf = 4.448 221 615 260 5 N);
    /// standard gravity 9.806 65 m/s² (CGPM 1901).
    pub fn si_factor(self) -> f64 {
        match self {
            Unit::Second => 1.0,
            Unit::Millisecond => 1e-3,
            Unit::Microsecond => 1e-6,
            Unit::Pascal => 1.0,
            Unit::Hectopascal => 100.0,
            Unit::Kilopascal => 1e3,
            Unit::Megapascal => 1e6,
            Unit::Millibar => 100.0,
            Unit::Bar => 1e5,
            Unit::Psi => PSI_PA,
            Unit::StandardGravity => STANDARD_GRAVITY,
            Unit::MetrePerSecondSquared => 1.0,
            Unit::FootPerSecondSquared => 0.3048,
            Unit::Metre => 1.0,
            Unit::Centimetre => 1e-2,
            Unit::Millimetre => 1e-3,
            Unit::Inch => 0.0254,
            Unit::Foot => 0.3048,
            Unit::Fraction => 1.0,
            Unit::Percent => 1e-2,
        }
    }

    /// `x` in this unit, in SI.
    pub fn to_si(self, x: f64) -> f64 {
        self.si_factor() * x
    }
}

impl std::fmt::Display for Unit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.symbol())
    }
}

/// Which file column a quantity comes from: a header name, and the unit when the header does
/// not say it (`time [ms]` does).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ColumnSelector {
    /// The header, whole (`pressure [kPa]`) or without its unit (`pressure`), any case.
    pub name: String,
    /// The unit; `None` takes it from the header's brackets.
    pub unit: Option<Unit>,
}

impl ColumnSelector {
    /// Parses the command-line form `NAME` or `NAME:UNIT` (the last `:` splits).
    pub fn parse(spec: &str) -> Result<Self, DropTestError> {
        let bad = |reason: &str| DropTestError::BadSelector {
            spec: spec.to_owned(),
            reason: reason.to_owned(),
        };
        let (name, unit) = match spec.rsplit_once(':') {
            Some((n, u)) => {
                let unit = Unit::parse(u)
                    .ok_or_else(|| bad(&format!("`{u}` is not a unit (known: {})", unit_list())))?;
                (n.trim(), Some(unit))
            }
            None => (spec.trim(), None),
        };
        if name.is_empty() {
            return Err(bad("the column name is empty"));
        }
        Ok(Self {
            name: name.to_owned(),
            unit,
        })
    }
}

/// Whether the pressure column is gauge or absolute.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum PressureReference {
    /// Gauge pressure, relative to ambient (the simulation's convention). Default.
    #[default]
    Gauge,
    /// Absolute pressure; the ambient pressure (Pa) is subtracted on import.
    Absolute {
        /// Ambient pressure to subtract (Pa).
        ambient_pa: f64,
    },
}

/// How the file's columns map to quantities. Channels left `None` are detected from the header
/// names when `auto_detect` is on (see [`detect_quantity`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ColumnMapping {
    /// The time column. `None`: detected.
    pub time: Option<ColumnSelector>,
    /// The gauge-pressure column.
    pub pressure: Option<ColumnSelector>,
    /// The acceleration column.
    pub acceleration: Option<ColumnSelector>,
    /// The displacement (stroke) column.
    pub displacement: Option<ColumnSelector>,
    /// The lid-position column.
    pub lid_position: Option<ColumnSelector>,
    /// Detect the columns not given from the header names. Default true.
    pub auto_detect: bool,
    /// Gauge or absolute pressure. Default gauge.
    pub pressure_reference: PressureReference,
    /// Flip the acceleration's sign (an accelerometer mounted the other way up). Default false.
    pub negate_acceleration: bool,
    /// The acceleration column is an accelerometer's specific force, reading +1 g at rest and 0
    /// in free fall; 1 g is subtracted to get the payload's acceleration (`a = f − g`).
    /// Default false.
    pub acceleration_includes_gravity: bool,
}

impl Default for ColumnMapping {
    fn default() -> Self {
        Self {
            time: None,
            pressure: None,
            acceleration: None,
            displacement: None,
            lid_position: None,
            auto_detect: true,
            pressure_reference: PressureReference::Gauge,
            negate_acceleration: false,
            acceleration_includes_gravity: false,
        }
    }
}

impl ColumnMapping {
    /// The selector given for a quantity.
    pub fn selector(&self, q: Quantity) -> Option<&ColumnSelector> {
        match q {
            Quantity::Time => self.time.as_ref(),
            Quantity::Pressure => self.pressure.as_ref(),
            Quantity::Acceleration => self.acceleration.as_ref(),
            Quantity::Displacement => self.displacement.as_ref(),
            Quantity::LidPosition => self.lid_position.as_ref(),
        }
    }
}

/// How the text is split into fields.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct CsvFormat {
    /// Field delimiter, e.g. `,`, `;` or tab.
    pub delimiter: char,
    /// Numbers use a decimal comma (`1,5`), as in files written with a `;` delimiter in much of
    /// Europe.
    pub decimal_comma: bool,
}

/// Import settings: the format (detected when `None`) and the column mapping.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ImportOptions {
    /// Field delimiter; `None` detects it.
    pub delimiter: Option<char>,
    /// Decimal comma; `None` detects it.
    pub decimal_comma: Option<bool>,
    /// The column mapping.
    pub mapping: ColumnMapping,
}

/// One column the import used.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImportedColumn {
    /// What it holds.
    pub quantity: Quantity,
    /// The header as written in the file.
    pub header: String,
    /// The unit it was read in.
    pub unit: Unit,
    /// 0-based column index.
    pub index: usize,
}

/// A measured drop test, in SI (see the module documentation for each channel's convention).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DropTest {
    /// Where it came from (file name), for messages.
    pub source: String,
    /// The format the text was read in.
    pub format: CsvFormat,
    /// The columns used.
    pub columns: Vec<ImportedColumn>,
    /// Time (s), strictly increasing.
    pub time_s: Vec<f64>,
    /// Gauge pressure (Pa).
    pub pressure_pa: Option<Vec<f64>>,
    /// Acceleration, up positive (m/s²).
    pub accel_mps2: Option<Vec<f64>>,
    /// Displacement down since touch-down (m).
    pub displacement_m: Option<Vec<f64>>,
    /// Lid position (fraction of full open, –).
    pub lid_fraction: Option<Vec<f64>>,
    /// Things the import decided that the user should know (e.g. which of several matching
    /// columns was taken).
    pub notes: Vec<String>,
}

impl DropTest {
    /// The samples of a channel, if measured (`Time` gives the time stamps).
    pub fn channel(&self, q: Quantity) -> Option<&[f64]> {
        match q {
            Quantity::Time => Some(&self.time_s),
            Quantity::Pressure => self.pressure_pa.as_deref(),
            Quantity::Acceleration => self.accel_mps2.as_deref(),
            Quantity::Displacement => self.displacement_m.as_deref(),
            Quantity::LidPosition => self.lid_fraction.as_deref(),
        }
    }

    fn channel_mut(&mut self, q: Quantity) -> Option<&mut Vec<f64>> {
        match q {
            Quantity::Time => Some(&mut self.time_s),
            Quantity::Pressure => self.pressure_pa.as_mut(),
            Quantity::Acceleration => self.accel_mps2.as_mut(),
            Quantity::Displacement => self.displacement_m.as_mut(),
            Quantity::LidPosition => self.lid_fraction.as_mut(),
        }
    }

    /// The measured channels present, in report order.
    pub fn quantities(&self) -> Vec<Quantity> {
        Quantity::CHANNELS
            .into_iter()
            .filter(|q| self.channel(*q).is_some())
            .collect()
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// True when there are no samples (an imported test always has at least two).
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// The test as a data logger typically writes it: a `#` comment line, then time in ms,
    /// gauge pressure in kPa, acceleration in g (standard gravity) and stroke in mm (the
    /// channels present), `;` between columns and a decimal comma. What [`parse_csv`] reads
    /// back with every conversion exercised; for examples and round-trip tests.
    pub fn to_logger_csv(&self) -> String {
        use crate::physics::atmosphere::STANDARD_GRAVITY;
        use std::fmt::Write as _;
        type FromSi = fn(f64) -> f64;
        // (header, samples, conversion from SI, decimals)
        let mut cols: Vec<(&str, &[f64], FromSi, usize)> =
            vec![("time [ms]", &self.time_s, |t| 1e3 * t, 4)];
        if let Some(p) = &self.pressure_pa {
            cols.push(("pressure [kPa]", p, |p| 1e-3 * p, 5));
        }
        if let Some(a) = &self.accel_mps2 {
            cols.push(("acceleration [g]", a, |a| a / STANDARD_GRAVITY, 5));
        }
        if let Some(x) = &self.displacement_m {
            cols.push(("stroke [mm]", x, |x| 1e3 * x, 4));
        }
        let header: Vec<&str> = cols.iter().map(|c| c.0).collect();
        let mut s = format!("# synthetic drop test\n{}\n", header.join(";"));
        for k in 0..self.len() {
            let row: Vec<String> = cols
                .iter()
                .map(|(_, v, f, d)| format!("{:.*}", *d, f(v[k])).replace('.', ","))
                .collect();
            let _ = writeln!(s, "{}", row.join(";"));
        }
        s
    }
}

/// Why a drop test could not be imported or aligned. Row errors carry the file line (1-based,
/// counting the header), the data row (1-based) and the column's header.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum DropTestError {
    /// The file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        message: String,
    },
    /// The text has no header row.
    #[error("{source_name}: the file is empty (no header row)")]
    Empty {
        /// The file.
        source_name: String,
    },
    /// The header has no data rows after it, or only one.
    #[error("{source_name}: {found} data row(s); a drop test needs at least 2")]
    TooFewRows {
        /// The file.
        source_name: String,
        /// Data rows found.
        found: usize,
    },
    /// The CSV reader failed (e.g. text that is not UTF-8).
    #[error("{source_name}: line {line}: {message}")]
    Csv {
        /// The file.
        source_name: String,
        /// 1-based line.
        line: u64,
        /// What the reader said.
        message: String,
    },
    /// A row has a different number of fields than the header.
    #[error(
        "{source_name}: line {line} (data row {row}) has {found} field(s) but the header has {expected} (delimiter `{delimiter}`)"
    )]
    RaggedRow {
        /// The file.
        source_name: String,
        /// 1-based file line.
        line: u64,
        /// 1-based data row.
        row: usize,
        /// Fields in the header.
        expected: usize,
        /// Fields in this row.
        found: usize,
        /// The delimiter used.
        delimiter: char,
    },
    /// A cell is not a number.
    #[error(
        "{source_name}: line {line} (data row {row}), column `{column}`: `{value}` is not a number{hint}"
    )]
    BadNumber {
        /// The file.
        source_name: String,
        /// 1-based file line.
        line: u64,
        /// 1-based data row.
        row: usize,
        /// The column's header.
        column: String,
        /// The cell as written.
        value: String,
        /// A hint, e.g. about the decimal separator (may be empty).
        hint: String,
    },
    /// Time does not increase from one row to the next.
    #[error(
        "{source_name}: line {line} (data row {row}), column `{column}`: time {} s does not increase (previous row {} s)",
        fmt_value(*.time_s),
        fmt_value(*.previous_s)
    )]
    TimeNotIncreasing {
        /// The file.
        source_name: String,
        /// 1-based file line.
        line: u64,
        /// 1-based data row.
        row: usize,
        /// The time column's header.
        column: String,
        /// This row's time (s).
        time_s: f64,
        /// The previous row's time (s).
        previous_s: f64,
    },
    /// A column asked for is not in the header.
    #[error(
        "{source_name}: no column `{name}` for {quantity}; the header has {}",
        list(available)
    )]
    MissingColumn {
        /// The file.
        source_name: String,
        /// The quantity.
        quantity: Quantity,
        /// The name asked for.
        name: String,
        /// The headers present.
        available: Vec<String>,
    },
    /// No time column was given or recognised.
    #[error(
        "{source_name}: no time column (name one with --time-col NAME:UNIT, or call it `time [s]`); the header has {}",
        list(available)
    )]
    NoTimeColumn {
        /// The file.
        source_name: String,
        /// The headers present.
        available: Vec<String>,
    },
    /// No measured channel was given or recognised.
    #[error(
        "{source_name}: no pressure, acceleration, displacement or lid-position column (name one, e.g. --pressure-col NAME:kPa); the header has {}",
        list(available)
    )]
    NoChannel {
        /// The file.
        source_name: String,
        /// The headers present.
        available: Vec<String>,
    },
    /// A column's unit is neither given nor in its header.
    #[error(
        "{source_name}: column `{column}` ({quantity}) has no unit; write it in the header, e.g. `{column} [{example}]`, or give NAME:UNIT"
    )]
    MissingUnit {
        /// The file.
        source_name: String,
        /// The column's header.
        column: String,
        /// The quantity.
        quantity: Quantity,
        /// An example unit.
        example: &'static str,
    },
    /// A unit is not known.
    #[error(
        "{source_name}: column `{column}`: unknown unit `{unit}` (known: {})",
        unit_list()
    )]
    UnknownUnit {
        /// The file.
        source_name: String,
        /// The column's header.
        column: String,
        /// The unit as written.
        unit: String,
    },
    /// A unit measures something else than the column's quantity.
    #[error(
        "{source_name}: column `{column}` is used for {quantity} but its unit `{unit}` is a unit of {}",
        unit.quantity()
    )]
    UnitMismatch {
        /// The file.
        source_name: String,
        /// The column's header.
        column: String,
        /// The quantity it is used for.
        quantity: Quantity,
        /// The unit.
        unit: Unit,
    },
    /// One column was mapped to two quantities.
    #[error("{source_name}: column `{column}` is mapped to both {first} and {second}")]
    DuplicateColumn {
        /// The file.
        source_name: String,
        /// The column's header.
        column: String,
        /// The first quantity.
        first: Quantity,
        /// The second.
        second: Quantity,
    },
    /// A `NAME:UNIT` column selector could not be read.
    #[error("column selector `{spec}`: {reason}")]
    BadSelector {
        /// The selector as given.
        spec: String,
        /// What is wrong.
        reason: String,
    },
    /// An alignment specification could not be read.
    #[error("alignment `{spec}`: {reason} (use accel:5g, pressure:1000Pa, offset:0.012s or none)")]
    BadAlignment {
        /// The specification as given.
        spec: String,
        /// What is wrong.
        reason: String,
    },
    /// Alignment or filtering needs a channel the test does not have.
    #[error("{source_name}: the test has no {quantity} column, which {purpose} needs")]
    ChannelMissing {
        /// The file.
        source_name: String,
        /// The missing quantity.
        quantity: Quantity,
        /// What needed it.
        purpose: &'static str,
    },
    /// The alignment threshold is never reached.
    #[error(
        "the {side} {quantity} never reaches the alignment threshold {} {}",
        fmt_value(*.threshold),
        quantity.si_unit()
    )]
    ThresholdNotReached {
        /// `measured` or `simulated`.
        side: &'static str,
        /// The channel.
        quantity: Quantity,
        /// The threshold (SI).
        threshold: f64,
    },
    /// The CFC filter failed.
    #[error("{source_name}: acceleration filter: {error}")]
    Filter {
        /// The file.
        source_name: String,
        /// The cause.
        error: CfcError,
    },
}

fn list(v: &[String]) -> String {
    if v.is_empty() {
        "no columns".into()
    } else {
        v.iter()
            .map(|s| format!("`{s}`"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn unit_list() -> String {
    Unit::ALL
        .iter()
        .map(|u| u.symbol())
        .collect::<Vec<_>>()
        .join(", ")
}

/// A header cell split into its name and the unit in trailing brackets: `time [ms]`,
/// `pressure (kPa)`. Returns `(name, Some(unit text))`, trimmed.
pub fn split_header(header: &str) -> (String, Option<String>) {
    let h = header.trim();
    for (open, close) in [('[', ']'), ('(', ')'), ('{', '}')] {
        if let Some(stripped) = h.strip_suffix(close)
            && let Some(i) = stripped.rfind(open)
        {
            let name = stripped[..i].trim().trim_end_matches(['_', '-']).trim();
            let unit = stripped[i + open.len_utf8()..].trim();
            return (name.to_owned(), Some(unit.to_owned()));
        }
    }
    (h.to_owned(), None)
}

/// The quantity a header name suggests, for auto-detection: `time`/`t`; `pressure`/`p`/
/// `press`; `accel…`/`acc`/`a`/`deceleration`; `displacement`/`disp`/`stroke`/`s`/`x`;
/// `lid…`/`valve…`. The unit (when given) must agree; a bare unit decides for the names
/// `a`, `p`, `s`, `x`.
pub fn detect_quantity(name: &str, unit: Option<Unit>) -> Option<Quantity> {
    let n = name.trim().to_lowercase();
    let by_name = if n == "t" || n.starts_with("time") || n == "zeit" || n == "cas" {
        Some(Quantity::Time)
    } else if n == "p" || n.contains("pressure") || n.starts_with("press") || n == "tlak" {
        Some(Quantity::Pressure)
    } else if n == "a"
        || n == "acc"
        || n.contains("accel")
        || n.contains("deceleration")
        || n == "az"
        || n == "g"
    {
        Some(Quantity::Acceleration)
    } else if n == "s"
        || n == "x"
        || n == "z"
        || n.starts_with("disp")
        || n.contains("stroke")
        || n.contains("displacement")
    {
        Some(Quantity::Displacement)
    } else if n.contains("lid") || n.contains("valve") || n.contains("flap") {
        Some(Quantity::LidPosition)
    } else {
        None
    };
    match (by_name, unit) {
        (Some(q), Some(u)) if u.quantity() != q => None,
        (q, _) => q,
    }
}

/// Detects the delimiter (`,`, `;`, tab or `|`: the one that splits the first lines into the
/// same number of fields, most fields winning) and the decimal comma (a non-comma delimiter and
/// numbers like `1,25`).
pub fn detect_format(text: &str) -> CsvFormat {
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .take(20)
        .collect();
    let mut best = (',', 1usize);
    for d in [',', ';', '\t', '|'] {
        let counts: Vec<usize> = lines.iter().map(|l| l.split(d).count()).collect();
        let Some(&first) = counts.first() else {
            continue;
        };
        // The header and most data lines agree (a ragged row must not hide the delimiter).
        let agree = counts.iter().filter(|&&c| c == first).count();
        if first > best.1 && 2 * agree > counts.len() {
            best = (d, first);
        }
    }
    let delimiter = best.0;
    let decimal_comma = delimiter != ','
        && lines.iter().skip(1).any(|l| {
            l.split(delimiter).any(|f| {
                let f = f.trim().trim_matches('"');
                let mut parts = f.splitn(2, ',');
                let (a, b) = (parts.next().unwrap_or(""), parts.next());
                matches!(b, Some(b) if !b.is_empty()
                    && a.trim_start_matches(['-', '+']).chars().all(|c| c.is_ascii_digit())
                    && b.chars().all(|c| c.is_ascii_digit() || c == 'e' || c == 'E' || c == '-' || c == '+'))
            })
        });
    CsvFormat {
        delimiter,
        decimal_comma,
    }
}

/// One header cell as the column-mapping step sees it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeaderInfo {
    /// 0-based column index.
    pub index: usize,
    /// The header as written.
    pub header: String,
    /// The name without its bracketed unit.
    pub name: String,
    /// The unit in brackets, as written.
    pub unit_text: Option<String>,
    /// That unit, if known.
    pub unit: Option<Unit>,
    /// The quantity auto-detection would map it to ([`detect_quantity`]).
    pub suggested: Option<Quantity>,
}

/// What a column-mapping dialog shows before the import: the detected format, every header
/// with its unit and suggested quantity, and the first rows as text.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CsvPreview {
    /// The format detected (or fixed by the options).
    pub format: CsvFormat,
    /// The header cells.
    pub headers: Vec<HeaderInfo>,
    /// Up to `max_rows` data rows, cell by cell, as written.
    pub rows: Vec<Vec<String>>,
}

/// Previews CSV text for the column-mapping step: no conversion, no mapping; errors only when
/// the text has no header or cannot be split at all.
pub fn preview_csv(
    text: &str,
    source_name: &str,
    options: &ImportOptions,
    max_rows: usize,
) -> Result<CsvPreview, DropTestError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let detected = detect_format(text);
    let format = CsvFormat {
        delimiter: options.delimiter.unwrap_or(detected.delimiter),
        decimal_comma: options.decimal_comma.unwrap_or(detected.decimal_comma),
    };
    let delimiter = u8::try_from(u32::from(format.delimiter)).map_err(|_| DropTestError::Csv {
        source_name: source_name.to_owned(),
        line: 1,
        message: format!(
            "the delimiter `{}` is not a single-byte character",
            format.delimiter
        ),
    })?;
    let mut reader = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .flexible(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let err = |e: csv::Error| DropTestError::Csv {
        source_name: source_name.to_owned(),
        line: e.position().map_or(1, |p| p.line()),
        message: e.to_string(),
    };
    let header_row = reader.headers().map_err(err)?.clone();
    if header_row.iter().all(str::is_empty) {
        return Err(DropTestError::Empty {
            source_name: source_name.to_owned(),
        });
    }
    let headers = header_row
        .iter()
        .enumerate()
        .map(|(index, h)| {
            let (name, unit_text) = split_header(h);
            let unit = unit_text.as_deref().and_then(Unit::parse);
            HeaderInfo {
                index,
                header: h.to_owned(),
                suggested: detect_quantity(&name, unit),
                name,
                unit_text,
                unit,
            }
        })
        .collect();
    let mut rows = Vec::new();
    for record in reader.records().take(max_rows) {
        rows.push(record.map_err(err)?.iter().map(str::to_owned).collect());
    }
    Ok(CsvPreview {
        format,
        headers,
        rows,
    })
}

/// Reads a drop test from a CSV file (see [`parse_csv`]).
pub fn load_csv(path: &Path, options: &ImportOptions) -> Result<DropTest, DropTestError> {
    let bytes = std::fs::read(path).map_err(|e| DropTestError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let text = String::from_utf8(bytes).map_err(|e| DropTestError::Csv {
        source_name: path.display().to_string(),
        line: 1 + std::str::from_utf8(&e.as_bytes()[..e.utf8_error().valid_up_to()])
            .map_or(0, |s| s.matches('\n').count() as u64),
        message: "the file is not UTF-8 text".into(),
    })?;
    parse_csv(&text, &path.display().to_string(), options)
}

/// Parses a drop test from CSV text: a header row, then one row per sample. Lines starting
/// with `#` are comments; blank lines are skipped; fields are trimmed. The delimiter and the
/// decimal comma are detected unless `options` fix them; the columns are mapped by
/// `options.mapping` and, where it leaves them open, by their header names and the units in
/// their brackets (`time [ms]`, `pressure [kPa]`). Every value is converted to SI.
pub fn parse_csv(
    text: &str,
    source_name: &str,
    options: &ImportOptions,
) -> Result<DropTest, DropTestError> {
    let src = source_name.to_owned();
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let detected = detect_format(text);
    let format = CsvFormat {
        delimiter: options.delimiter.unwrap_or(detected.delimiter),
        decimal_comma: options.decimal_comma.unwrap_or(detected.decimal_comma),
    };
    let mut delim = [0u8; 4];
    let delim_bytes = format.delimiter.encode_utf8(&mut delim).as_bytes();
    if delim_bytes.len() != 1 {
        return Err(DropTestError::Csv {
            source_name: src,
            line: 1,
            message: format!(
                "the delimiter `{}` is not a single-byte character",
                format.delimiter
            ),
        });
    }
    let mut reader = csv::ReaderBuilder::new()
        .delimiter(delim_bytes[0])
        .has_headers(true)
        .flexible(true)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let csv_err = |e: csv::Error, src: &str| DropTestError::Csv {
        source_name: src.to_owned(),
        line: e.position().map_or(1, |p| p.line()),
        message: e.to_string(),
    };
    let headers: Vec<String> = reader
        .headers()
        .map_err(|e| csv_err(e, &src))?
        .iter()
        .map(str::to_owned)
        .collect();
    if headers.is_empty() || headers.iter().all(String::is_empty) {
        return Err(DropTestError::Empty { source_name: src });
    }
    let columns = map_columns(&headers, &options.mapping, &src)?;
    let mut time_s = Vec::new();
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let mut rows = 0usize;
    let mut record = csv::StringRecord::new();
    loop {
        match reader.read_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => return Err(csv_err(e, &src)),
        }
        rows += 1;
        let line = record.position().map_or(0, |p| p.line());
        if record.len() != headers.len() {
            return Err(DropTestError::RaggedRow {
                source_name: src,
                line,
                row: rows,
                expected: headers.len(),
                found: record.len(),
                delimiter: format.delimiter,
            });
        }
        for (k, col) in columns.iter().enumerate() {
            let cell = &record[col.index];
            let x = parse_number(cell, format.decimal_comma).ok_or_else(|| {
                DropTestError::BadNumber {
                    source_name: src.clone(),
                    line,
                    row: rows,
                    column: col.header.clone(),
                    value: cell.to_owned(),
                    hint: number_hint(cell, format),
                }
            })?;
            let si = col.unit.to_si(x);
            if col.quantity == Quantity::Time {
                if let Some(&prev) = time_s.last()
                    && si <= prev
                {
                    return Err(DropTestError::TimeNotIncreasing {
                        source_name: src,
                        line,
                        row: rows,
                        column: col.header.clone(),
                        time_s: si,
                        previous_s: prev,
                    });
                }
                time_s.push(si);
            }
            values[k].push(si);
        }
    }
    if rows < 2 {
        return Err(DropTestError::TooFewRows {
            source_name: src,
            found: rows,
        });
    }
    let mut test = DropTest {
        source: src,
        format,
        columns: Vec::new(),
        time_s,
        pressure_pa: None,
        accel_mps2: None,
        displacement_m: None,
        lid_fraction: None,
        notes: Vec::new(),
    };
    for (col, v) in columns.iter().zip(values) {
        let v = match col.quantity {
            Quantity::Time => continue,
            Quantity::Pressure => match options.mapping.pressure_reference {
                PressureReference::Gauge => v,
                PressureReference::Absolute { ambient_pa } => {
                    v.into_iter().map(|p| p - ambient_pa).collect()
                }
            },
            Quantity::Acceleration => {
                let m = &options.mapping;
                let sign = if m.negate_acceleration { -1.0 } else { 1.0 };
                let g = if m.acceleration_includes_gravity {
                    STANDARD_GRAVITY
                } else {
                    0.0
                };
                v.into_iter().map(|a| sign * a - g).collect()
            }
            _ => v,
        };
        match col.quantity {
            Quantity::Pressure => test.pressure_pa = Some(v),
            Quantity::Acceleration => test.accel_mps2 = Some(v),
            Quantity::Displacement => test.displacement_m = Some(v),
            Quantity::LidPosition => test.lid_fraction = Some(v),
            Quantity::Time => {}
        }
    }
    test.notes = columns.iter().filter_map(|c| c.note.clone()).collect();
    test.columns = columns
        .into_iter()
        .map(|c| ImportedColumn {
            quantity: c.quantity,
            header: c.header,
            unit: c.unit,
            index: c.index,
        })
        .collect();
    Ok(test)
}

/// A column chosen for a quantity, with the note of how.
struct Mapped {
    quantity: Quantity,
    header: String,
    unit: Unit,
    index: usize,
    note: Option<String>,
}

fn map_columns(
    headers: &[String],
    mapping: &ColumnMapping,
    src: &str,
) -> Result<Vec<Mapped>, DropTestError> {
    let parsed: Vec<(String, Option<String>)> = headers.iter().map(|h| split_header(h)).collect();
    let header_unit = |i: usize| -> Result<Option<Unit>, DropTestError> {
        match &parsed[i].1 {
            None => Ok(None),
            Some(u) => Unit::parse(u)
                .map(Some)
                .ok_or_else(|| DropTestError::UnknownUnit {
                    source_name: src.to_owned(),
                    column: headers[i].clone(),
                    unit: u.clone(),
                }),
        }
    };
    let mut out: Vec<Mapped> = Vec::new();
    for q in [Quantity::Time].into_iter().chain(Quantity::CHANNELS) {
        let (index, given_unit, note) = match mapping.selector(q) {
            Some(sel) => {
                let want = sel.name.trim().to_lowercase();
                let i = headers
                    .iter()
                    .position(|h| h.trim().to_lowercase() == want)
                    .or_else(|| parsed.iter().position(|(n, _)| n.to_lowercase() == want))
                    .ok_or_else(|| DropTestError::MissingColumn {
                        source_name: src.to_owned(),
                        quantity: q,
                        name: sel.name.clone(),
                        available: headers.to_vec(),
                    })?;
                (i, sel.unit, None)
            }
            None if mapping.auto_detect => {
                let taken: Vec<usize> = out.iter().map(|m| m.index).collect();
                let hits: Vec<usize> = (0..headers.len())
                    .filter(|i| !taken.contains(i))
                    .filter(|&i| {
                        let unit = header_unit(i).ok().flatten();
                        detect_quantity(&parsed[i].0, unit) == Some(q)
                    })
                    .collect();
                let Some(&i) = hits.first() else {
                    continue;
                };
                let note = (hits.len() > 1).then(|| {
                    format!(
                        "{} columns look like {q}: {}; took `{}` (name another with a column option)",
                        hits.len(),
                        list(&hits.iter().map(|&k| headers[k].clone()).collect::<Vec<_>>()),
                        headers[i]
                    )
                });
                (i, None, note)
            }
            None => continue,
        };
        if let Some(m) = out.iter().find(|m| m.index == index) {
            return Err(DropTestError::DuplicateColumn {
                source_name: src.to_owned(),
                column: headers[index].clone(),
                first: m.quantity,
                second: q,
            });
        }
        let unit = match given_unit {
            Some(u) => u,
            None => header_unit(index)?.ok_or_else(|| DropTestError::MissingUnit {
                source_name: src.to_owned(),
                column: headers[index].clone(),
                quantity: q,
                example: match q {
                    Quantity::Time => "s",
                    Quantity::Pressure => "kPa",
                    Quantity::Acceleration => "g",
                    Quantity::Displacement => "mm",
                    Quantity::LidPosition => "%",
                },
            })?,
        };
        if unit.quantity() != q {
            return Err(DropTestError::UnitMismatch {
                source_name: src.to_owned(),
                column: headers[index].clone(),
                quantity: q,
                unit,
            });
        }
        out.push(Mapped {
            quantity: q,
            header: headers[index].clone(),
            unit,
            index,
            note,
        });
    }
    if out.first().is_none_or(|m| m.quantity != Quantity::Time) {
        return Err(DropTestError::NoTimeColumn {
            source_name: src.to_owned(),
            available: headers.to_vec(),
        });
    }
    if out.len() < 2 {
        return Err(DropTestError::NoChannel {
            source_name: src.to_owned(),
            available: headers.to_vec(),
        });
    }
    Ok(out)
}

/// Parses one cell: a finite decimal number, with a decimal comma when `decimal_comma`.
fn parse_number(cell: &str, decimal_comma: bool) -> Option<f64> {
    let c = cell.trim();
    let x: f64 = if decimal_comma {
        if c.contains('.') && c.contains(',') {
            return None;
        }
        c.replace(',', ".").parse().ok()?
    } else {
        c.parse().ok()?
    };
    x.is_finite().then_some(x)
}

fn number_hint(cell: &str, format: CsvFormat) -> String {
    let c = cell.trim();
    if c.is_empty() {
        " (the cell is empty)".into()
    } else if !format.decimal_comma && c.contains(',') {
        " (a decimal comma? this file was read with a decimal point; the delimiter is `".to_owned()
            + &format.delimiter.to_string()
            + "`)"
    } else if format.decimal_comma && c.contains('.') {
        " (this file was read with a decimal comma)".into()
    } else {
        String::new()
    }
}

/// How measured time is put on the simulation's clock (`t = 0` at touch-down).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Alignment {
    /// The measured time already starts at touch-down. Default.
    #[default]
    None,
    /// The measured time of touch-down (s): `t_sim = t_measured − offset`.
    Offset {
        /// Measured time that is the simulation's `t = 0` (s).
        offset_s: f64,
    },
    /// Shift so that the acceleration first reaches `threshold_mps2` at the same time in both.
    Acceleration {
        /// Threshold (m/s², up positive).
        threshold_mps2: f64,
    },
    /// Shift so that the gauge pressure first reaches `threshold_pa` at the same time in both.
    Pressure {
        /// Threshold (Pa, gauge).
        threshold_pa: f64,
    },
}

impl Alignment {
    /// Parses `accel:5g`, `accel:49m/s2`, `pressure:1000Pa`, `pressure:1kPa`,
    /// `offset:0.012s`, `offset:12ms` or `none`. The unit is required.
    pub fn parse(spec: &str) -> Result<Self, DropTestError> {
        let bad = |reason: String| DropTestError::BadAlignment {
            spec: spec.to_owned(),
            reason,
        };
        let s = spec.trim();
        if s.eq_ignore_ascii_case("none") {
            return Ok(Alignment::None);
        }
        let (kind, value) = s
            .split_once(':')
            .ok_or_else(|| bad("expected KIND:VALUE".into()))?;
        let want = match kind.trim().to_lowercase().as_str() {
            "accel" | "acceleration" | "a" => Quantity::Acceleration,
            "pressure" | "p" => Quantity::Pressure,
            "offset" | "time" | "t" => Quantity::Time,
            other => {
                return Err(bad(format!(
                    "`{other}` is not accel, pressure, offset or none"
                )));
            }
        };
        let v = value.trim();
        let split = v
            .char_indices()
            .find(|&(i, c)| {
                !(c.is_ascii_digit()
                    || c == '.'
                    || ((c == '-' || c == '+')
                        && (i == 0 || matches!(v.as_bytes()[i - 1], b'e' | b'E')))
                    || ((c == 'e' || c == 'E') && i > 0))
            })
            .map_or(v.len(), |(i, _)| i);
        let (num, unit) = v.split_at(split);
        let x: f64 = num
            .parse()
            .ok()
            .filter(|x: &f64| x.is_finite())
            .ok_or_else(|| bad(format!("`{num}` is not a number")))?;
        let unit = Unit::parse(unit).ok_or_else(|| {
            bad(if unit.trim().is_empty() {
                format!("give the unit of `{num}`")
            } else {
                format!("`{unit}` is not a unit")
            })
        })?;
        if unit.quantity() != want {
            return Err(bad(format!("`{unit}` is not a unit of {want}")));
        }
        let si = unit.to_si(x);
        Ok(match want {
            Quantity::Acceleration => Alignment::Acceleration { threshold_mps2: si },
            Quantity::Pressure => Alignment::Pressure { threshold_pa: si },
            _ => Alignment::Offset { offset_s: si },
        })
    }

    /// A short description, e.g. `acceleration reaches 49.03 m/s^2 (5.00 g)`.
    pub fn describe(&self) -> String {
        match *self {
            Alignment::None => "none (measured t = 0 is touch-down)".into(),
            Alignment::Offset { offset_s } => format!("manual offset {offset_s} s"),
            Alignment::Acceleration { threshold_mps2 } => format!(
                "acceleration first reaches {threshold_mps2:.3} m/s^2 ({:.2} g)",
                threshold_mps2 / STANDARD_GRAVITY
            ),
            Alignment::Pressure { threshold_pa } => {
                format!("gauge pressure first reaches {threshold_pa:.0} Pa")
            }
        }
    }
}

/// The first time `x(t)` reaches `level` (`x ≥ level`), linearly interpolated between samples;
/// `None` if it never does. A record that starts at or above the level gives its first time.
pub fn first_crossing(t: &[f64], x: &[f64], level: f64) -> Option<f64> {
    let k = x.iter().position(|&v| v >= level)?;
    if k == 0 {
        return t.first().copied();
    }
    let (t0, t1, x0, x1) = (t[k - 1], t[k], x[k - 1], x[k]);
    Some(if x1 > x0 {
        t0 + (level - x0) / (x1 - x0) * (t1 - t0)
    } else {
        t1
    })
}

/// A measured test on the simulation's clock, acceleration filtered if asked: what a GUI
/// overlays on the simulated curves. All SI.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AlignedTest {
    /// The test, with `time_s` shifted (`t_sim = t_measured − offset_s`) and the acceleration
    /// filtered when `filter` is set.
    pub test: DropTest,
    /// The measured time of touch-down, subtracted from every time stamp (s).
    pub offset_s: f64,
    /// How the offset was found.
    pub alignment: Alignment,
    /// The CFC filter applied to the acceleration, if any.
    pub filter: Option<Cfc>,
    /// The acceleration before filtering (m/s²), when a filter was applied.
    pub unfiltered_accel_mps2: Option<Vec<f64>>,
}

/// Puts a measured test on the simulation's clock.
///
/// First the acceleration is low-pass filtered with `filter` (SAE J211 CFC, [`crate::validation::cfc`]), so
/// a threshold is found on the filtered signal as J211 intends; then the offset is found:
/// for a threshold alignment, `offset = t_measured* − t_simulated*`, the difference of the
/// first times each reaches the threshold; `sim_time_s`/`sim_channel` give the simulated
/// series of the threshold's quantity (the same bag and sign conventions as the test).
pub fn align(
    test: &DropTest,
    alignment: Alignment,
    filter: Option<Cfc>,
    sim_time_s: &[f64],
    sim_channel: impl Fn(Quantity) -> Option<Vec<f64>>,
) -> Result<AlignedTest, DropTestError> {
    let mut out = test.clone();
    let mut unfiltered = None;
    if let Some(cfc) = filter {
        let a = test
            .accel_mps2
            .as_ref()
            .ok_or_else(|| DropTestError::ChannelMissing {
                source_name: test.source.clone(),
                quantity: Quantity::Acceleration,
                purpose: "the CFC filter",
            })?;
        let filtered =
            cfc.filter_timed(&test.time_s, a)
                .map_err(|error| DropTestError::Filter {
                    source_name: test.source.clone(),
                    error,
                })?;
        unfiltered = Some(a.clone());
        out.accel_mps2 = Some(filtered);
    }
    let threshold = |q: Quantity, level: f64| -> Result<f64, DropTestError> {
        let measured = out
            .channel(q)
            .ok_or_else(|| DropTestError::ChannelMissing {
                source_name: test.source.clone(),
                quantity: q,
                purpose: "the alignment",
            })?;
        let tm = first_crossing(&out.time_s, measured, level).ok_or(
            DropTestError::ThresholdNotReached {
                side: "measured",
                quantity: q,
                threshold: level,
            },
        )?;
        let sim = sim_channel(q).unwrap_or_default();
        let ts =
            first_crossing(sim_time_s, &sim, level).ok_or(DropTestError::ThresholdNotReached {
                side: "simulated",
                quantity: q,
                threshold: level,
            })?;
        Ok(tm - ts)
    };
    let offset_s = match alignment {
        Alignment::None => 0.0,
        Alignment::Offset { offset_s } => offset_s,
        Alignment::Acceleration { threshold_mps2 } => {
            threshold(Quantity::Acceleration, threshold_mps2)?
        }
        Alignment::Pressure { threshold_pa } => threshold(Quantity::Pressure, threshold_pa)?,
    };
    if let Some(t) = out.channel_mut(Quantity::Time) {
        for v in t.iter_mut() {
            *v -= offset_s;
        }
    }
    Ok(AlignedTest {
        test: out,
        offset_s,
        alignment,
        filter,
        unfiltered_accel_mps2: unfiltered,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<DropTest, DropTestError> {
        parse_csv(text, "t.csv", &ImportOptions::default())
    }

    #[test]
    fn units_convert_to_si() {
        let cases = [
            ("ms", 12.0, 0.012),
            ("kPa", 1.5, 1500.0),
            ("psi", 1.0, 6894.757293168361),
            ("g", 2.0, 19.6133),
            ("m/s²", 3.0, 3.0),
            ("mm", 250.0, 0.25),
            ("%", 50.0, 0.5),
            ("bar", 0.1, 10_000.0),
            ("in", 1.0, 0.0254),
        ];
        for (u, x, si) in cases {
            let unit = Unit::parse(u).unwrap_or_else(|| panic!("{u}"));
            assert!((unit.to_si(x) - si).abs() < 1e-9 * si.abs().max(1.0), "{u}");
        }
        for u in Unit::ALL {
            assert_eq!(Unit::parse(u.symbol()), Some(u), "{u:?}");
        }
        assert_eq!(Unit::parse("furlong"), None);
    }

    #[test]
    fn headers_split_into_name_and_unit() {
        assert_eq!(
            split_header(" time [ms] "),
            ("time".into(), Some("ms".into()))
        );
        assert_eq!(
            split_header("pressure (kPa)"),
            ("pressure".into(), Some("kPa".into()))
        );
        assert_eq!(split_header("lid"), ("lid".into(), None));
        assert_eq!(
            detect_quantity("Time", Some(Unit::Second)),
            Some(Quantity::Time)
        );
        assert_eq!(
            detect_quantity("accel_z", None),
            Some(Quantity::Acceleration)
        );
        assert_eq!(detect_quantity("p", Some(Unit::Second)), None);
    }

    #[test]
    fn auto_detected_columns_are_converted() {
        let t = parse(
            "time [ms],pressure [kPa],acceleration [g],stroke [mm],lid [%]\n\
             0,0,-1,0,0\n1,1.5,2,10,50\n2,3,4,20,100\n",
        )
        .unwrap();
        assert_eq!(t.time_s, vec![0.0, 0.001, 0.002]);
        assert_eq!(t.pressure_pa.as_deref(), Some(&[0.0, 1500.0, 3000.0][..]));
        let a = t.accel_mps2.unwrap();
        assert!((a[2] - 4.0 * STANDARD_GRAVITY).abs() < 1e-12);
        assert_eq!(t.displacement_m.as_deref(), Some(&[0.0, 0.01, 0.02][..]));
        assert_eq!(t.lid_fraction.as_deref(), Some(&[0.0, 0.5, 1.0][..]));
        assert_eq!(t.columns.len(), 5);
    }

    #[test]
    fn semicolon_and_decimal_comma_are_detected() {
        let t = parse("Zeit [s];Druck;p [kPa]\n0,000;1;0,5\n0,001;2;1,25\n").unwrap();
        assert_eq!(t.format.delimiter, ';');
        assert!(t.format.decimal_comma);
        assert_eq!(t.time_s, vec![0.0, 0.001]);
        assert_eq!(t.pressure_pa.as_deref(), Some(&[500.0, 1250.0][..]));
        let tab = parse("t [s]\tp [Pa]\n0.0\t1\n0.1\t2\n").unwrap();
        assert_eq!(tab.format.delimiter, '\t');
        assert!(!tab.format.decimal_comma);
    }

    #[test]
    fn explicit_mapping_overrides_detection_and_gives_units() {
        let mut o = ImportOptions::default();
        o.mapping.time = Some(ColumnSelector::parse("clock:ms").unwrap());
        o.mapping.pressure = Some(ColumnSelector::parse("ch1:psi").unwrap());
        o.mapping.acceleration = Some(ColumnSelector::parse("ch2:g").unwrap());
        o.mapping.acceleration_includes_gravity = true;
        o.mapping.negate_acceleration = true;
        o.mapping.pressure_reference = PressureReference::Absolute {
            ambient_pa: 101_325.0,
        };
        let t = parse_csv("clock,ch1,ch2\n0,14.7,-1\n1,15.7,-13.5\n", "x.csv", &o).unwrap();
        let p = t.pressure_pa.unwrap();
        assert!((p[0] - (14.7 * PSI_PA - 101_325.0)).abs() < 1e-6);
        let a = t.accel_mps2.unwrap();
        // Reads −1 g at rest upside down: 0 m/s² kinematic; −13.5 → 12.5 g deceleration.
        assert!(a[0].abs() < 1e-12, "{}", a[0]);
        assert!((a[1] - 12.5 * STANDARD_GRAVITY).abs() < 1e-9);
    }

    #[test]
    fn selectors_and_alignments_parse() {
        assert_eq!(ColumnSelector::parse("pressure [kPa]").unwrap().unit, None);
        let s = ColumnSelector::parse("a:b:kPa").unwrap();
        assert_eq!((s.name.as_str(), s.unit), ("a:b", Some(Unit::Kilopascal)));
        assert!(matches!(
            ColumnSelector::parse("p:parsec"),
            Err(DropTestError::BadSelector { .. })
        ));
        assert_eq!(
            Alignment::parse("accel:5g").unwrap(),
            Alignment::Acceleration {
                threshold_mps2: 5.0 * STANDARD_GRAVITY
            }
        );
        assert_eq!(
            Alignment::parse("pressure:1kPa").unwrap(),
            Alignment::Pressure {
                threshold_pa: 1000.0
            }
        );
        assert_eq!(
            Alignment::parse("offset:-12ms").unwrap(),
            Alignment::Offset { offset_s: -0.012 }
        );
        assert_eq!(
            Alignment::parse("offset:1e-3s").unwrap(),
            Alignment::Offset { offset_s: 1e-3 }
        );
        for bad in [
            "accel:5",
            "accel:5Pa",
            "speed:3m",
            "offset",
            "pressure:xkPa",
        ] {
            assert!(
                matches!(
                    Alignment::parse(bad),
                    Err(DropTestError::BadAlignment { .. })
                ),
                "{bad}"
            );
        }
    }

    #[test]
    fn crossing_is_interpolated() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let x = [0.0, 0.0, 10.0, 20.0];
        assert_eq!(first_crossing(&t, &x, 5.0), Some(1.5));
        assert_eq!(first_crossing(&t, &x, 25.0), None);
        assert_eq!(first_crossing(&t, &x, -1.0), Some(0.0));
    }

    #[test]
    fn offset_alignment_shifts_time() {
        let t = parse("time [s],pressure [Pa]\n0.01,0\n0.02,5\n").unwrap();
        let a = align(&t, Alignment::Offset { offset_s: 0.01 }, None, &[], |_| {
            None
        })
        .unwrap();
        assert!(a.test.time_s[0].abs() < 1e-15);
        assert!((a.test.time_s[1] - 0.01).abs() < 1e-15);
        // Threshold alignment on a channel the test lacks.
        assert!(matches!(
            align(
                &t,
                Alignment::Acceleration {
                    threshold_mps2: 1.0
                },
                None,
                &[],
                |_| None
            ),
            Err(DropTestError::ChannelMissing { .. })
        ));
    }

    #[test]
    fn preview_shows_headers_units_and_suggestions() {
        let p = preview_csv(
            "# logger\ntime [ms];ch1 [kPa];lid [%];x\n0;1,5;0;7\n1;2,5;50;8\n2;3;100;9\n",
            "p.csv",
            &ImportOptions::default(),
            2,
        )
        .unwrap();
        assert_eq!(p.format.delimiter, ';');
        assert!(p.format.decimal_comma);
        assert_eq!(p.headers.len(), 4);
        assert_eq!(p.headers[0].suggested, Some(Quantity::Time));
        assert_eq!(p.headers[1].unit, Some(Unit::Kilopascal));
        assert_eq!(p.headers[1].suggested, None);
        assert_eq!(p.headers[2].suggested, Some(Quantity::LidPosition));
        assert_eq!(p.headers[3].unit_text, None);
        assert_eq!(
            p.rows,
            vec![vec!["0", "1,5", "0", "7"], vec!["1", "2,5", "50", "8"]]
        );
        assert!(matches!(
            preview_csv("", "e.csv", &ImportOptions::default(), 5),
            Err(DropTestError::Empty { .. })
        ));
    }

    #[test]
    fn bad_rows_are_located() {
        match parse("time [s],pressure [Pa]\n0,1\n0.1,x1\n") {
            Err(DropTestError::BadNumber {
                line,
                row,
                column,
                value,
                ..
            }) => {
                assert_eq!((line, row), (3, 2));
                assert_eq!(column, "pressure [Pa]");
                assert_eq!(value, "x1");
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(
            parse("time [s],pressure [Pa]\n0,1\n0.1,2,3\n"),
            Err(DropTestError::RaggedRow {
                line: 3,
                row: 2,
                expected: 2,
                found: 3,
                ..
            })
        ));
        assert!(matches!(parse(""), Err(DropTestError::Empty { .. })));
        assert!(matches!(
            parse("time [s],pressure [Pa]\n"),
            Err(DropTestError::TooFewRows { found: 0, .. })
        ));
        assert!(matches!(
            parse("time [s],pressure [Pa]\n0,1\n0,2\n"),
            Err(DropTestError::TimeNotIncreasing { row: 2, .. })
        ));
        assert!(matches!(
            parse("time [s],pressure\n0,1\n1,2\n"),
            Err(DropTestError::MissingUnit { .. })
        ));
        assert!(matches!(
            parse("time [s],pressure [kpsi]\n0,1\n1,2\n"),
            Err(DropTestError::UnknownUnit { .. })
        ));
        assert!(matches!(
            parse("time [s],foo [Pa]\n0,1\n1,2\n"),
            Err(DropTestError::NoChannel { .. })
        ));
        assert!(matches!(
            parse("when [s],pressure [Pa]\n0,1\n1,2\n"),
            Err(DropTestError::NoTimeColumn { .. })
        ));
        let mut o = ImportOptions::default();
        o.mapping.pressure = Some(ColumnSelector::parse("p2:kPa").unwrap());
        assert!(matches!(
            parse_csv("time [s],p1 [Pa]\n0,1\n1,2\n", "x", &o),
            Err(DropTestError::MissingColumn { .. })
        ));
        o.mapping.pressure = Some(ColumnSelector::parse("time:kPa").unwrap());
        assert!(matches!(
            parse_csv("time [s],p1 [Pa]\n0,1\n1,2\n", "x", &o),
            Err(DropTestError::DuplicateColumn { .. })
        ));
    }
}
