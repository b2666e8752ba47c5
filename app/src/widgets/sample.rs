//! Reading a trace at an arbitrary time (linear interpolation between recorded points).

/// The value of the series `ys` over the sorted times `ts` at time `t`, linearly interpolated
/// and held at the ends. `None` for an empty series.
pub fn at(ts: &[f64], ys: &[f64], t: f64) -> Option<f64> {
    let n = ts.len().min(ys.len());
    if n == 0 {
        return None;
    }
    if t <= ts[0] || n == 1 {
        return Some(ys[0]);
    }
    if t >= ts[n - 1] {
        return Some(ys[n - 1]);
    }
    let k = ts[..n].partition_point(|&x| x <= t).clamp(1, n - 1);
    let (t0, t1) = (ts[k - 1], ts[k]);
    let (y0, y1) = (ys[k - 1], ys[k]);
    if t1 > t0 {
        Some(y0 + (y1 - y0) * (t - t0) / (t1 - t0))
    } else {
        Some(y1)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn interpolates_and_holds() {
        let ts = [0.0, 1.0, 2.0];
        let ys = [0.0, 10.0, 30.0];
        assert_eq!(super::at(&ts, &ys, 0.5), Some(5.0));
        assert_eq!(super::at(&ts, &ys, 1.5), Some(20.0));
        assert_eq!(super::at(&ts, &ys, -1.0), Some(0.0));
        assert_eq!(super::at(&ts, &ys, 9.0), Some(30.0));
        assert_eq!(super::at(&[], &[], 1.0), None);
    }
}
