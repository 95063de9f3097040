//! Bearing coefficients tabulated against the rotor speed, interpolated as ROSS 3.1.0 interpolates its
//! `speed=` tables (`BearingCoefficient` and `_AxisInterpolator` in ross/bearing_seal_element.py).
//!
//! A table gives values k_0 … k_{n−1} (stiffness in N/m, damping in N·s/m: the module is unit-blind) at
//! strictly ascending speeds Ω_0 < … < Ω_{n−1}, rad/s. One point is a constant, two points a straight line,
//! three or more the shape-preserving piecewise cubic Hermite interpolant (PCHIP) of scipy's
//! `PchipInterpolator`, with its node slopes d_j:
//!
//! ```text
//! h_j = Ω_{j+1} − Ω_j,   m_j = (k_{j+1} − k_j) / h_j                       segments j = 0 … n−2
//! interior nodes j = 1 … n−2:
//!   d_j = 0                                    if m_{j−1} or m_j is 0, or they differ in sign
//!   1/d_j = (w₁/m_{j−1} + w₂/m_j) / (w₁ + w₂)   otherwise,  w₁ = 2h_j + h_{j−1},  w₂ = h_j + 2h_{j−1}
//! end nodes (d_0 shown; d_{n−1} is the same with h_{n−2}, h_{n−3}, m_{n−2}, m_{n−3}):
//!   d_0 = ((2h_0 + h_1) m_0 − h_0 m_1) / (h_0 + h_1)
//!   d_0 = 0      if the sign of d_0 differs from that of m_0
//!   d_0 = 3 m_0  else if m_0 and m_1 differ in sign and |d_0| > 3|m_0|
//! two points: d_0 = d_1 = m_0
//! Ω_j ≤ Ω ≤ Ω_{j+1}, s = Ω − Ω_j:
//!   k(Ω) = k_j + d_j s + c₂ s² + c₃ s³,  c₂ = (m_j − d_j)/h_j − τ,  c₃ = τ/h_j,  τ = (d_j + d_{j+1} − 2m_j)/h_j
//! outside the table, the straight line with the end slope:
//!   k(Ω) = k_0 + d_0 (Ω − Ω_0)  below,   k(Ω) = k_{n−1} + d_{n−1} (Ω − Ω_{n−1})  above
//! ```
//!
//! The interior slopes are Fritsch and Butland's weighted harmonic mean (SIAM J. Sci. Stat. Comput. 5
//! (1984) 300–304), which keeps every segment monotone and within its two node values (Fritsch and Carlson,
//! SIAM J. Numer. Anal. 17 (1980) 238–246); the end formula is the one-sided three-point estimate of Moler,
//! Numerical Computing with MATLAB, section 3.6. The curve passes through every point and is C¹.
//!
//! Outside the table ROSS 3.1.0 extrapolates with the PCHIP end derivative d_0 or d_{n−1} (in
//! `_AxisInterpolator.__init__`, `self._slopes = (derivative(self.lower), derivative(self.upper))` of the
//! `PchipInterpolator`; `__call__` clips the speed to the table and adds the distance times that slope), not
//! with the last segment's slope m_j and not with the cubic. With two points it uses `interp1d(kind="linear",
//! fill_value="extrapolate")`, the same line.
//!
//! **Speed sign.** The table is looked up at |Ω|: "the stiffness at 6000 rpm" of a counter-rotating HPR
//! (Ω_H < 0) is the tabulated one at 6000 rpm, so k(−Ω) = k(Ω) and the speeds of a table are ≥ 0. ROSS looks
//! up the signed speed, so the two differ only for Ω < 0. Cross-coupled coefficients of a fluid-film bearing
//! change sign with the sense of rotation; that is the caller's business, this module returns the table.
//!
//! ```
//! use rubsim::model::coefficient_table::CoefficientTable;
//! // A stiffness peaking at 200 rad/s, N/m.
//! let k = CoefficientTable::new(vec![100.0, 200.0, 300.0], vec![1e7, 2e7, 1e7]).unwrap();
//! assert_eq!(k.value_at(200.0), 2e7);
//! // d_0 = (3 m_0 − m_1)/2 = 2e5 N/m per rad/s, d_1 = 0 (a maximum), and at the middle of the first
//! // segment the Hermite cubic gives k_0/2 + h d_0/8 + k_1/2 = 1.75e7 N/m.
//! assert!((k.value_at(150.0) / 1.75e7 - 1.0).abs() < 1e-15);
//! // The counter-rotating shaft sees the same table.
//! assert_eq!(k.value_at(-150.0), k.value_at(150.0));
//! // Past the table, the line with the end slope d_2 = −2e5: 1e7 − 20 × 2e5 = 6e6 N/m.
//! assert!((k.value_at(320.0) / 6e6 - 1.0).abs() < 1e-15);
//! assert!(k.extrapolates(320.0) && !k.extrapolates(-250.0));
//! ```

/// A coefficient as a function of the rotor speed: a constant, a line, or a PCHIP curve through a table,
/// extrapolated linearly. Values keep the unit they were given in (N/m, N·s/m, …).
#[derive(Debug, Clone, PartialEq)]
pub struct CoefficientTable {
    /// Ω_j, strictly ascending, ≥ 0, rad/s.
    speeds_rad_s: Vec<f64>,
    /// k_j, in the coefficient's unit.
    values: Vec<f64>,
    /// PCHIP node slopes d_j = dk/d|Ω| at Ω_j, coefficient unit per rad/s.
    node_slopes: Vec<f64>,
    /// [d_j, c₂, c₃] of segment j, so that a lookup is one binary search and a Horner evaluation.
    segments: Vec<[f64; 3]>,
}

impl CoefficientTable {
    /// The table k_j at speeds Ω_j (rad/s). Errors, as a reason without the field name: different lengths,
    /// no point, a non-finite or negative speed, speeds not strictly ascending, a non-finite value, or
    /// slopes that overflow (points too close for the values' size).
    pub fn new(speeds_rad_s: Vec<f64>, values: Vec<f64>) -> Result<CoefficientTable, String> {
        if speeds_rad_s.len() != values.len() {
            return Err(format!(
                "{} speeds but {} values; give one value per speed",
                speeds_rad_s.len(),
                values.len()
            ));
        }
        if speeds_rad_s.is_empty() {
            return Err("the table is empty; give at least one speed and value".to_string());
        }
        if let Some(speed) = speeds_rad_s.iter().find(|s| !s.is_finite()) {
            return Err(format!("speed {speed} rad/s is not finite"));
        }
        if let Some(speed) = speeds_rad_s.iter().find(|&&s| s < 0.0) {
            return Err(format!(
                "speed {speed} rad/s is negative; the table is looked up at |speed|, so its speeds are >= 0"
            ));
        }
        if let Some(pair) = speeds_rad_s.windows(2).find(|pair| pair[1] <= pair[0]) {
            return Err(format!(
                "speeds must be strictly ascending, but {} rad/s follows {} rad/s",
                pair[1], pair[0]
            ));
        }
        if let Some(value) = values.iter().find(|v| !v.is_finite()) {
            return Err(format!("value {value} is not finite"));
        }
        let node_slopes = pchip_node_slopes(&speeds_rad_s, &values);
        let segments: Vec<[f64; 3]> = (0..speeds_rad_s.len().saturating_sub(1))
            .map(|j| {
                let h = speeds_rad_s[j + 1] - speeds_rad_s[j];
                let slope = (values[j + 1] - values[j]) / h;
                let (d0, d1) = (node_slopes[j], node_slopes[j + 1]);
                let tau = (d0 + d1 - 2.0 * slope) / h;
                [d0, (slope - d0) / h - tau, tau / h]
            })
            .collect();
        if segments.iter().flatten().chain(&node_slopes).any(|c| !c.is_finite()) {
            return Err(
                "the slopes between the points overflow; the speeds are too close together".to_string()
            );
        }
        Ok(CoefficientTable { speeds_rad_s, values, node_slopes, segments })
    }

    /// The same value at every speed. Errors if `value` is not finite.
    pub fn constant(value: f64) -> Result<CoefficientTable, String> {
        CoefficientTable::new(vec![0.0], vec![value])
    }

    /// Ω_j, rad/s.
    pub fn speeds_rad_s(&self) -> &[f64] {
        &self.speeds_rad_s
    }

    /// k_j, in the coefficient's unit.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The coefficient at the signed rotor speed `speed_rad_s`, looked up at |Ω|. NaN for a NaN speed.
    pub fn value_at(&self, speed_rad_s: f64) -> f64 {
        let speed = speed_rad_s.abs();
        match self.locate(speed) {
            Location::Below => self.values[0] + (speed - self.speeds_rad_s[0]) * self.node_slopes[0],
            Location::Above => {
                let last = self.speeds_rad_s.len() - 1;
                self.values[last] + (speed - self.speeds_rad_s[last]) * self.node_slopes[last]
            }
            Location::Segment(j) => {
                let s = speed - self.speeds_rad_s[j];
                let [c1, c2, c3] = self.segments[j];
                ((c3 * s + c2) * s + c1) * s + self.values[j]
            }
            Location::Undefined => f64::NAN,
        }
    }

    /// dk/d|Ω| at |`speed_rad_s`|, coefficient unit per rad/s: the end slope outside the table, the right
    /// derivative at a node (equal to the left one: the curve is C¹). For the signed speed,
    /// dk/dΩ = sign(Ω) × this, which jumps at Ω = 0 unless this is 0 there. NaN for a NaN speed.
    pub fn derivative_at(&self, speed_rad_s: f64) -> f64 {
        let speed = speed_rad_s.abs();
        match self.locate(speed) {
            Location::Below => self.node_slopes[0],
            Location::Above => self.node_slopes[self.node_slopes.len() - 1],
            Location::Segment(j) => {
                let s = speed - self.speeds_rad_s[j];
                let [c1, c2, c3] = self.segments[j];
                (3.0 * c3 * s + 2.0 * c2) * s + c1
            }
            Location::Undefined => f64::NAN,
        }
    }

    /// Whether |`speed_rad_s`| lies outside [Ω_0, Ω_{n−1}], where the value is extrapolated (ROSS warns
    /// there). Never for a single point, which is a constant rather than a table with a range.
    pub fn extrapolates(&self, speed_rad_s: f64) -> bool {
        let speed = speed_rad_s.abs();
        let (first, last) = (self.speeds_rad_s[0], self.speeds_rad_s[self.speeds_rad_s.len() - 1]);
        self.speeds_rad_s.len() > 1 && (speed < first || speed > last)
    }

    /// Where |Ω| = `speed` (≥ 0 or NaN) falls. The last node counts as `Above`, whose line starts there
    /// with value k_{n−1}, so every node, the last included, returns its value exactly.
    fn locate(&self, speed: f64) -> Location {
        let last = self.speeds_rad_s.len() - 1;
        if speed.is_nan() {
            Location::Undefined
        } else if speed < self.speeds_rad_s[0] {
            Location::Below
        } else if speed >= self.speeds_rad_s[last] {
            Location::Above
        } else {
            // Ω_j ≤ speed < Ω_{j+1}; j < last because speed < Ω_last, j ≥ 0 because speed ≥ Ω_0.
            Location::Segment(self.speeds_rad_s.partition_point(|&node| node <= speed) - 1)
        }
    }
}

/// Where a speed falls relative to the table's nodes.
enum Location {
    Below,
    Above,
    Segment(usize),
    Undefined,
}

/// scipy's PCHIP node slopes d_j (module doc), for finite, strictly ascending speeds.
fn pchip_node_slopes(speeds: &[f64], values: &[f64]) -> Vec<f64> {
    let n = speeds.len();
    if n == 1 {
        return vec![0.0];
    }
    let h: Vec<f64> = speeds.windows(2).map(|w| w[1] - w[0]).collect();
    let m: Vec<f64> = values.windows(2).zip(&h).map(|(v, h)| (v[1] - v[0]) / h).collect();
    if n == 2 {
        return vec![m[0], m[0]];
    }
    let mut d = vec![0.0; n];
    for j in 1..n - 1 {
        let (m_before, m_after) = (m[j - 1], m[j]);
        if m_before == 0.0 || m_after == 0.0 || sign(m_before) != sign(m_after) {
            continue;
        }
        let w1 = 2.0 * h[j] + h[j - 1];
        let w2 = h[j] + 2.0 * h[j - 1];
        // The reciprocal of the weighted harmonic mean, computed in scipy's order of operations.
        d[j] = 1.0 / ((w1 / m_before + w2 / m_after) / (w1 + w2));
    }
    d[0] = end_slope(h[0], h[1], m[0], m[1]);
    d[n - 1] = end_slope(h[n - 2], h[n - 3], m[n - 2], m[n - 3]);
    d
}

/// One-sided three-point slope at an end node from the end segment (`h0`, `m0`) and its neighbour (`h1`,
/// `m1`), limited so that the end segment stays monotone.
fn end_slope(h0: f64, h1: f64, m0: f64, m1: f64) -> f64 {
    let d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
    if sign(d) != sign(m0) {
        0.0
    } else if sign(m0) != sign(m1) && d.abs() > 3.0 * m0.abs() {
        3.0 * m0
    } else {
        d
    }
}

/// −1, 0 or +1, as numpy's `sign` (0 for ±0).
fn sign(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One table of ROSS reference values.
    struct Reference {
        name: &'static str,
        speeds_rad_s: &'static [f64],
        values: &'static [f64],
        /// (speed rad/s, ROSS value, dvalue/dspeed, PCHIP's cubic extrapolation or NaN).
        points: &'static [(f64, f64, f64, f64)],
    }

    /// Printed by scripts/ross/coefficient_tables.py with ROSS 3.1.0, scipy 1.18.1, numpy 2.5.5 and Python
    /// 3.13.0: the values are `BearingElement(n=0, kxx=values, cxx=values, speed=speeds).K(frequency=x,
    /// speed=x)[0, 0]`, which the script also rebuilt from scipy's `PchipInterpolator` with ROSS's
    /// extrapolation rule (identical, difference 0); the slopes are `PchipInterpolator.derivative()` inside
    /// the table and the end slope outside; the last column is PCHIP's own cubic extrapolation, which
    /// ROSS does not use.
    const REFERENCES: &[Reference] = &[
        Reference {
            name: "monotone_unequal",
            speeds_rad_s: &[100.0, 250.0, 300.0, 600.0, 1000.0],
            values: &[10000000.0, 13000000.0, 13500000.0, 22000000.0, 25000000.0],
            points: &[
                (50.0, 8625000.0, 27500.0, 8497076.023391813),
                (55.0, 8762500.0, 27500.0, 8658940.789473685),
                (100.0, 10000000.0, 27500.0, 10000000.0),
                (137.5, 10960012.335526315, 23708.88157894737, 10960012.335526315),
                (175.0, 11778782.894736843, 19967.105263157893, 11778782.894736843),
                (220.0, 12577473.684210526, 15542.105263157895, 12577473.684210526),
                (250.0, 13000000.0, 12631.578947368422, 13000000.0),
                (262.5, 13135836.003228331, 9471.116219917823, 13135836.003228331),
                (275.0, 13246001.271766776, 8524.26139698689, 13246001.271766776),
                (290.0, 13383273.723341811, 10309.998043435728, 13383273.723341811),
                (300.0, 13500000.0, 13271.375464684015, 13500000.0),
                (375.0, 15216474.278840048, 30551.452375710258, 15216474.278840048),
                (450.0, 17790244.91705549, 36132.611714694605, 17790244.91705549),
                (540.0, 20774995.181681924, 27387.43172638049, 20774995.181681924),
                (600.0, 22000000.0, 12198.177676537587, 22000000.0),
                (700.0, 23154897.49430524, 10724.658314350798, 23154897.49430524),
                (800.0, 24109908.883826878, 8200.455580865604, 24109908.883826878),
                (920.0, 24844136.67425968, 3784.5102505694767, 24844136.67425968),
                (1000.0, 25000000.0, 0.0, 25000000.0),
                (1120.0, 25000000.0, 0.0, 24598874.715261962),
                (2000.0, 25000000.0, 0.0, -18265945.330296103),
            ],
        },
        Reference {
            name: "local_extremum",
            speeds_rad_s: &[50.0, 200.0, 400.0, 600.0, 800.0],
            values: &[5000000.0, 8000000.0, 9000000.0, 7000000.0, 7500000.0],
            points: &[
                (5.0, 3810714.2857142854, 26428.571428571428, 3817577.7310924367),
                (25.0, 4339285.714285715, 26428.571428571428, 4338439.542483661),
                (50.0, 5000000.0, 26428.571428571428, 5000000.0),
                (87.5, 5968323.266806723, 24881.82773109244, 5968323.266806723),
                (125.0, 6841123.949579832, 21334.03361344538, 6841123.949579832),
                (170.0, 7656739.49579832, 14435.29411764706, 7656739.49579832),
                (200.0, 8000000.0, 8235.29411764706, 8000000.0),
                (250.0, 8387867.647058825, 7169.117647058823, 8387867.647058825),
                (300.0, 8705882.352941176, 5441.176470588235, 8705882.352941176),
                (360.0, 8948705.88235294, 2494.117647058824, 8948705.88235294),
                (400.0, 9000000.0, 0.0, 9000000.0),
                (450.0, 8687500.0, -11250.0, 8687500.0),
                (500.0, 8000000.0, -15000.0, 8000000.0),
                (560.0, 7208000.0, -9600.0, 7208000.0),
                (600.0, 7000000.0, 0.0, 7000000.0),
                (650.0, 7007812.5, 468.75, 7007812.5),
                (700.0, 7062500.0, 1875.0, 7062500.0),
                (760.0, 7256000.0, 4800.0, 7256000.0),
                (800.0, 7500000.0, 7500.0, 7500000.0),
                (860.0, 7950000.0, 7500.0, 8098500.0),
                (1600.0, 13500000.0, 7500.0, 69500000.0),
            ],
        },
        Reference {
            name: "flat_segment",
            speeds_rad_s: &[100.0, 200.0, 300.0, 400.0, 500.0],
            values: &[2000.0, 3000.0, 3000.0, 3000.0, 4500.0],
            points: &[
                (50.0, 1250.0, 15.0, 1312.5),
                (70.0, 1550.0, 15.0, 1563.5),
                (100.0, 2000.0, 15.0, 2000.0),
                (125.0, 2367.1875, 14.0625, 2367.1875),
                (150.0, 2687.5, 11.25, 2687.5),
                (180.0, 2944.0, 5.4, 2944.0),
                (200.0, 3000.0, 0.0, 3000.0),
                (225.0, 3000.0, 0.0, 3000.0),
                (250.0, 3000.0, 0.0, 3000.0),
                (280.0, 3000.0, 0.0, 3000.0),
                (300.0, 3000.0, 0.0, 3000.0),
                (325.0, 3000.0, 0.0, 3000.0),
                (350.0, 3000.0, 0.0, 3000.0),
                (380.0, 3000.0, 0.0, 3000.0),
                (400.0, 3000.0, 0.0, 3000.0),
                (425.0, 3128.90625, 9.843749999999998, 3128.90625),
                (450.0, 3468.75, 16.874999999999996, 3468.75),
                (480.0, 4056.0, 21.599999999999998, 4056.0),
                (500.0, 4500.0, 22.49999999999999, 4500.0),
                (530.0, 5175.0, 22.49999999999999, 5154.75),
                (1000.0, 15749.999999999995, 22.49999999999999, -78000.00000000001),
            ],
        },
        Reference {
            name: "decreasing",
            speeds_rad_s: &[100.0, 300.0, 500.0, 700.0],
            values: &[9000000.0, 8800000.0, 7000000.0, 6000000.0],
            points: &[
                (40.0, 9000000.0, 0.0, 8977320.0),
                (50.0, 9000000.0, 0.0, 8984375.0),
                (100.0, 9000000.0, 0.0, 9000000.0),
                (150.0, 8985625.0, -562.5, 8985625.0),
                (200.0, 8945000.0, -1050.0, 8945000.0),
                (260.0, 8866880.0, -1536.0, 8866880.0),
                (300.0, 8800000.0, -1800.0, 8800000.0),
                (350.0, 8528392.857142858, -8453.57142857143, 8528392.857142858),
                (400.0, 8015714.285714285, -11442.857142857145, 8015714.285714285),
                (460.0, 7340251.428571428, -10193.142857142859, 7340251.428571428),
                (500.0, 7000000.0, -6428.571428571429, 7000000.0),
                (550.0, 6691071.428571428, -5892.857142857143, 6691071.428571428),
                (600.0, 6414285.714285715, -5142.857142857142, 6414285.714285715),
                (660.0, 6139657.142857142, -3959.999999999999, 6139657.142857142),
                (700.0, 6000000.000000001, -3000.0, 6000000.000000001),
                (760.0, 5820000.000000001, -3000.0, 5869371.428571428),
                (1400.0, 3900000.000000001, -3000.0, 15099999.99999999),
            ],
        },
        Reference {
            name: "three_points",
            speeds_rad_s: &[100.0, 200.0, 400.0],
            values: &[1000000.0, 3000000.0, 2000000.0],
            points: &[
                (50.0, -416666.6666666665, 28333.333333333332, -187499.9999999997),
                (70.0, 150000.0, 28333.333333333332, 211500.00000000003),
                (100.0, 1000000.0, 28333.333333333332, 1000000.0),
                (125.0, 1710937.4999999998, 27812.5, 1710937.4999999998),
                (150.0, 2354166.6666666665, 22916.666666666664, 2354166.6666666665),
                (180.0, 2882666.6666666665, 11266.666666666664, 2882666.6666666665),
                (200.0, 3000000.0, 0.0, 3000000.0),
                (250.0, 2984375.0, -937.5, 2984375.0),
                (300.0, 2875000.0, -3750.0, 2875000.0),
                (360.0, 2488000.0, -9600.0, 2488000.0),
                (400.0, 2000000.0, -15000.0, 2000000.0),
                (460.0, 1100000.0, -15000.0, 803000.0),
                (800.0, -4000000.0, -15000.0, -24000000.0),
            ],
        },
        Reference {
            name: "two_points",
            speeds_rad_s: &[300.0, 900.0],
            values: &[12000000.0, 15000000.0],
            points: &[
                (120.0, 11100000.0, 5000.0, f64::NAN),
                (150.0, 11250000.0, 5000.0, f64::NAN),
                (300.0, 12000000.0, 5000.0, f64::NAN),
                (450.0, 12750000.0, 5000.0, f64::NAN),
                (600.0, 13500000.0, 5000.0, f64::NAN),
                (780.0, 14400000.0, 5000.0, f64::NAN),
                (900.0, 15000000.0, 5000.0, f64::NAN),
                (1080.0, 15900000.0, 5000.0, f64::NAN),
                (1800.0, 19500000.0, 5000.0, f64::NAN),
            ],
        },
        Reference {
            name: "one_point",
            speeds_rad_s: &[500.0],
            values: &[3000000.0],
            points: &[
                (250.0, 3000000.0, 0.0, f64::NAN),
                (350.0, 3000000.0, 0.0, f64::NAN),
                (500.0, 3000000.0, 0.0, f64::NAN),
                (650.0, 3000000.0, 0.0, f64::NAN),
                (1000.0, 3000000.0, 0.0, f64::NAN),
            ],
        },
    ];

    fn table(reference: &Reference) -> CoefficientTable {
        CoefficientTable::new(reference.speeds_rad_s.to_vec(), reference.values.to_vec()).unwrap()
    }

    #[test]
    fn values_and_slopes_agree_with_ross_and_scipy() {
        let (mut worst_value, mut worst_slope) = (0.0_f64, 0.0_f64);
        for reference in REFERENCES {
            let table = table(reference);
            let slope_scale = reference.points.iter().map(|p| p.2.abs()).fold(0.0, f64::max).max(1e-300);
            for &(speed, value, slope, _) in reference.points {
                let value_error = (table.value_at(speed) - value).abs() / value.abs();
                let slope_error = (table.derivative_at(speed) - slope).abs() / slope_scale;
                assert!(
                    value_error <= 1e-12,
                    "{} at {speed} rad/s: relative error {value_error:e}",
                    reference.name
                );
                assert!(
                    slope_error <= 1e-12,
                    "{} slope at {speed} rad/s: error {slope_error:e}",
                    reference.name
                );
                worst_value = worst_value.max(value_error);
                worst_slope = worst_slope.max(slope_error);
            }
        }
        println!("largest relative difference from ROSS: value {worst_value:e}, slope {worst_slope:e}");
    }

    #[test]
    fn the_reference_points_outside_the_tables_tell_linear_from_cubic_extrapolation() {
        let mut discriminating = 0;
        for reference in REFERENCES {
            let (first, last) = (reference.speeds_rad_s[0], *reference.speeds_rad_s.last().unwrap());
            for &(speed, value, _, cubic) in reference.points {
                if (speed < first || speed > last) && !cubic.is_nan() {
                    assert!((cubic - value).abs() > 1e-4 * value.abs(), "{} at {speed}", reference.name);
                    discriminating += 1;
                }
            }
        }
        assert!(discriminating >= 10);
    }

    #[test]
    fn a_hand_computed_peak() {
        // Ω = 0, 1, 2; k = 0, 1, 0: m = ±1, d_1 = 0 (sign change), d_0 = (3·1 − (−1))/2 = 2 (below
        // 3|m_0|, kept), d_2 = −2. At s = 1/2 the Hermite basis gives h10 = s(1 − s)² = 1/8 and
        // h01 = s²(3 − 2s) = 1/2, so k = 2/8 + 1/2 = 3/4; at 3/2 symmetrically 3/4.
        let table = CoefficientTable::new(vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 0.0]).unwrap();
        assert_eq!(table.value_at(0.5), 0.75);
        assert_eq!(table.value_at(1.5), 0.75);
        assert_eq!(table.derivative_at(0.0), 2.0);
        assert_eq!(table.derivative_at(1.0), 0.0);
        assert_eq!(table.value_at(3.0), -2.0);
        assert_eq!(table.value_at(2.5), -1.0);
    }

    /// Deterministic pseudo-random numbers in [0, 1) (64-bit LCG, Knuth's MMIX constants).
    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Random tables of 1 … 8 points with uneven spacing; every fourth one with repeated values (flat
    /// segments), every fourth one monotone.
    fn random_tables() -> Vec<CoefficientTable> {
        let mut random = Lcg(20260513);
        (0..200)
            .map(|i| {
                let n = 1 + i % 8;
                let mut speed = 50.0 * random.next();
                let mut value = 1e7 * (1.0 + random.next());
                let (mut speeds, mut values) = (Vec::new(), Vec::new());
                for _ in 0..n {
                    speeds.push(speed);
                    values.push(value);
                    speed += 10.0 + 500.0 * random.next().powi(2);
                    let step = 5e6 * (random.next() - 0.5);
                    value += match i % 4 {
                        0 if random.next() < 0.4 => 0.0,
                        1 => step.abs(),
                        _ => step,
                    };
                }
                CoefficientTable::new(speeds, values).unwrap()
            })
            .collect()
    }

    #[test]
    fn passes_through_every_point() {
        let mut tables = random_tables();
        tables.extend(REFERENCES.iter().map(table));
        for table in &tables {
            for (&speed, &value) in table.speeds_rad_s().iter().zip(table.values()) {
                assert_eq!(table.value_at(speed), value);
                assert_eq!(table.value_at(-speed), value);
            }
        }
    }

    #[test]
    fn every_segment_is_monotone_and_stays_between_its_end_values() {
        for table in random_tables() {
            let (speeds, values) = (table.speeds_rad_s(), table.values());
            for j in 0..speeds.len().saturating_sub(1) {
                let (low, high) = (values[j].min(values[j + 1]), values[j].max(values[j + 1]));
                let rising = values[j + 1] >= values[j];
                let mut previous = values[j];
                for step in 1..=200 {
                    let speed = speeds[j] + (speeds[j + 1] - speeds[j]) * step as f64 / 200.0;
                    let value = table.value_at(speed);
                    let slack = 1e-12 * low.abs().max(high.abs());
                    assert!(value >= low - slack && value <= high + slack, "{value} outside [{low}, {high}]");
                    let forward = if rising { value - previous } else { previous - value };
                    assert!(forward >= -slack, "segment {j} of {speeds:?} turns back at {speed}");
                    previous = value;
                }
            }
        }
    }

    #[test]
    fn monotone_data_gives_a_monotone_curve_across_the_nodes() {
        let table = CoefficientTable::new(
            vec![100.0, 150.0, 400.0, 420.0, 700.0, 1500.0],
            vec![1.0e7, 1.0e7, 1.6e7, 2.4e7, 2.41e7, 3.0e7],
        )
        .unwrap();
        let mut previous = table.value_at(0.0);
        for step in 1..=20_000 {
            let value = table.value_at(2000.0 * step as f64 / 20_000.0);
            assert!(value >= previous, "falls at step {step}");
            previous = value;
        }
    }

    /// One-sided difference quotients of `value_at` on each side of `speed`, over `delta`.
    fn one_sided_slopes(table: &CoefficientTable, speed: f64, delta: f64) -> (f64, f64) {
        let here = table.value_at(speed);
        ((here - table.value_at(speed - delta)) / delta, (table.value_at(speed + delta) - here) / delta)
    }

    #[test]
    fn the_slope_is_continuous_at_every_node_and_at_the_ends_of_the_table() {
        for table in random_tables().iter().filter(|t| t.speeds_rad_s().len() >= 2) {
            let speeds = table.speeds_rad_s();
            let segment_slopes: Vec<f64> = speeds
                .windows(2)
                .zip(table.values().windows(2))
                .map(|(s, v)| ((v[1] - v[0]) / (s[1] - s[0])).abs())
                .collect();
            let scale = segment_slopes.iter().fold(0.0, |a: f64, &b| a.max(b)).max(1.0);
            let delta = 1e-4;
            for &speed in speeds.iter().filter(|&&s| s > delta) {
                let (left, right) = one_sided_slopes(table, speed, delta);
                // A kink would show as a jump of the order of the segment slopes; the smooth curve leaves only
                // the O(δ) curvature term and rounding (1e7 × 1e-16 / 1e-4 ≈ 1e-5 absolute).
                assert!((left - right).abs() <= 1e-4 * scale, "{left} vs {right} at {speed} of {speeds:?}");
                let derivative = table.derivative_at(speed);
                assert!((derivative - right).abs() <= 1e-4 * scale, "{derivative} vs {right} at {speed}");
            }
        }
    }

    #[test]
    fn outside_the_table_the_curve_is_the_line_with_the_end_slope() {
        for table in random_tables().iter().filter(|t| t.speeds_rad_s().len() >= 2) {
            let (speeds, values) = (table.speeds_rad_s(), table.values());
            let last = speeds.len() - 1;
            let (first_slope, last_slope) =
                (table.derivative_at(speeds[0]), table.derivative_at(speeds[last]));
            for distance in [1.0, 37.5, 1000.0] {
                let above = values[last] + last_slope * distance;
                let scale = values[last].abs() + (last_slope * distance).abs();
                assert!((table.value_at(speeds[last] + distance) - above).abs() <= 1e-14 * scale);
                if speeds[0] > distance {
                    let below = values[0] - first_slope * distance;
                    let scale = values[0].abs() + (first_slope * distance).abs();
                    assert!((table.value_at(speeds[0] - distance) - below).abs() <= 1e-14 * scale);
                }
            }
            // The line's slope is the cubic's slope at the end node: a difference quotient taken just
            // inside the table matches it.
            let delta = 1e-6 * (speeds[last] - speeds[last - 1]);
            let inside = (values[last] - table.value_at(speeds[last] - delta)) / delta;
            let scale = last_slope
                .abs()
                .max((values[last] - values[last - 1]).abs() / (speeds[last] - speeds[last - 1]));
            assert!((inside - last_slope).abs() <= 1e-3 * scale.max(1.0), "{inside} vs {last_slope}");
        }
    }

    #[test]
    fn one_point_is_a_constant_and_two_points_a_line() {
        let constant = CoefficientTable::constant(2.5e3).unwrap();
        for speed in [0.0, -10.0, 1e4] {
            assert_eq!(constant.value_at(speed), 2.5e3);
            assert_eq!(constant.derivative_at(speed), 0.0);
            assert!(!constant.extrapolates(speed));
        }
        let line = CoefficientTable::new(vec![200.0, 600.0], vec![1e6, 3e6]).unwrap();
        for speed in [0.0, 150.0, 200.0, 333.0, 600.0, 1000.0] {
            let expected = 1e6 + 5e3 * (speed - 200.0);
            assert!((line.value_at(speed) - expected).abs() <= 1e-15 * 3e6, "{speed}");
            assert_eq!(line.value_at(-speed), line.value_at(speed));
            assert_eq!(line.derivative_at(speed), 5e3);
        }
        assert!(line.extrapolates(100.0) && line.extrapolates(-601.0) && !line.extrapolates(-600.0));
    }

    #[test]
    fn looks_up_the_magnitude_of_the_speed() {
        for table in random_tables() {
            for speed in [0.0, 12.0, 345.6, 2500.0] {
                assert_eq!(table.value_at(-speed), table.value_at(speed));
                assert_eq!(table.derivative_at(-speed), table.derivative_at(speed));
            }
        }
        assert!(CoefficientTable::constant(1.0).unwrap().value_at(f64::NAN).is_nan());
    }

    #[test]
    fn rejects_malformed_tables_with_a_reason() {
        let error = |speeds: &[f64], values: &[f64]| {
            CoefficientTable::new(speeds.to_vec(), values.to_vec()).expect_err("accepted a malformed table")
        };
        assert!(error(&[1.0, 2.0], &[1.0]).contains("2 speeds but 1 values"));
        assert!(error(&[], &[]).contains("empty"));
        assert!(error(&[1.0, f64::NAN], &[1.0, 2.0]).contains("not finite"));
        assert!(error(&[1.0, f64::INFINITY], &[1.0, 2.0]).contains("not finite"));
        assert!(error(&[-1.0, 2.0], &[1.0, 2.0]).contains("negative"));
        assert!(error(&[1.0, 3.0, 2.0], &[1.0, 2.0, 3.0]).contains("strictly ascending"));
        assert!(error(&[1.0, 1.0], &[1.0, 2.0]).contains("strictly ascending"));
        assert!(error(&[1.0, 2.0], &[1.0, f64::NAN]).contains("value NaN is not finite"));
        assert!(error(&[0.0, 1e-300], &[-1e300, 1e300]).contains("overflow"));
        assert!(CoefficientTable::constant(f64::INFINITY).is_err());
        assert!(CoefficientTable::new(vec![-0.0, 1.0], vec![1.0, 2.0]).is_ok());
    }
}
