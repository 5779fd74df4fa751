//! Orders as a user writes them (`runup --orders 2,1/3,0.5`): exact fractions `p/q` and
//! decimals, each resolved to a fraction `p/q` with `q ≤ 12`, the form order tracking needs
//! (an order `p/q` closes over `q` revolutions, [`super::order_tracking`]).
//!
//! A decimal within [`SNAP_TOL`] of such a fraction is taken as it (`0.3333` → `1/3`, said in
//! [`OrderRequest::snapped`]). The snap is unambiguous: two fractions with denominators ≤ 12
//! differ by at least `1/(12·11) ≈ 7.6e-3` (neighbours `a/b < c/d` of the Farey sequence of
//! order 12 have `c/d − a/b = 1/(bd)`), more than twice the tolerance. A decimal farther than
//! that from every such fraction is refused: no window of whole revolutions makes it
//! orthogonal to the mean and to 1X, so its tracked amplitude would carry both (a
//! one-revolution window reads `(4/π)·x̄` at 1/2X from a static offset alone).

/// Largest distance of a decimal from the fraction it is taken as.
pub const SNAP_TOL: f64 = 1e-3;

/// Largest denominator of a tracked order: its window in revolutions, at most the longest
/// common window order tracking accepts.
pub const MAX_DENOMINATOR: usize = super::order_tracking::MAX_WINDOW_REVS;

/// Orders are below this (a run-up's sampling resolves them).
pub const MAX_ORDER: f64 = 16.0;

/// One order as asked for and as it will be tracked.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OrderRequest {
    /// The text given.
    pub requested: String,
    /// `p/q` as a number.
    pub order: f64,
    /// `p/q` in lowest terms, or `p` when `q = 1`.
    pub fraction: String,
    /// A decimal that was moved to the fraction (not exactly `p/q`).
    pub snapped: bool,
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// `p/q` in lowest terms as text (`q = 1`: just `p`).
pub fn fraction_text(p: u64, q: u64) -> String {
    let g = gcd(p, q).max(1);
    let (p, q) = (p / g, q / g);
    if q == 1 {
        p.to_string()
    } else {
        format!("{p}/{q}")
    }
}

/// The fraction `p/q` (`q ≤ 12`, lowest terms) that `o` is to 1e-9, if any: the label of a
/// tracked order.
pub fn fraction_of(o: f64) -> Option<String> {
    (1..=MAX_DENOMINATOR as u64).find_map(|q| {
        let x = o * q as f64;
        let p = x.round();
        ((x - p).abs() < 1e-9 * x.abs().max(1.0) && p >= 1.0).then(|| fraction_text(p as u64, q))
    })
}

/// Parse one order (module documentation); the error is a sentence naming the value.
pub fn parse_order(text: &str) -> Result<OrderRequest, String> {
    let s = text.trim();
    let range = |o: f64| -> Result<(), String> {
        if o > 0.0 && o < MAX_ORDER {
            Ok(())
        } else {
            Err(format!("{s} is not an order in (0, {MAX_ORDER})"))
        }
    };
    if let Some((a, b)) = s.split_once('/') {
        let (Ok(p), Ok(q)) = (a.trim().parse::<u64>(), b.trim().parse::<u64>()) else {
            return Err(format!(
                "{s} is not a fraction p/q of two whole numbers (e.g. 1/3)"
            ));
        };
        if p == 0 || q == 0 {
            return Err(format!("{s}: p and q must be at least 1"));
        }
        let g = gcd(p, q);
        let (p, q) = (p / g, q / g);
        let order = p as f64 / q as f64;
        range(order)?;
        if q > MAX_DENOMINATOR as u64 {
            return Err(format!(
                "{s}: its denominator {q} exceeds {MAX_DENOMINATOR} (it closes only over {q} \
                 revolutions, which would smooth a run-up's resonances away)"
            ));
        }
        return Ok(OrderRequest {
            requested: s.to_string(),
            order,
            fraction: fraction_text(p, q),
            snapped: false,
        });
    }
    let x: f64 = s
        .parse()
        .map_err(|_| format!("{s} is not a number or a fraction p/q"))?;
    if !x.is_finite() {
        return Err(format!("{s} is not a finite order"));
    }
    range(x)?;
    // The nearest fraction p/q, p ≥ 1, q ≤ 12 (the smaller q on an exact tie).
    let (mut best, mut bd) = ((1u64, 1u64), f64::INFINITY);
    for q in 1..=MAX_DENOMINATOR as u64 {
        let p = (x * q as f64).round().max(1.0) as u64;
        let d = (x - p as f64 / q as f64).abs();
        if d < bd {
            (best, bd) = ((p, q), d);
        }
    }
    let (p, q) = best;
    let order = p as f64 / q as f64;
    if bd > SNAP_TOL {
        return Err(format!(
            "{s} is not within {SNAP_TOL} of a fraction p/q with q ≤ {MAX_DENOMINATOR} (the \
             nearest is {} = {order:.6}); give the order as such a fraction: one that is none \
             closes over no whole number of revolutions, so its tracked amplitude would carry \
             the mean and 1X",
            fraction_text(p, q)
        ));
    }
    Ok(OrderRequest {
        requested: s.to_string(),
        order,
        fraction: fraction_text(p, q),
        snapped: bd > 0.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fractions_and_decimals() {
        let o = parse_order("1/3").unwrap();
        assert_eq!(
            (o.order, o.fraction.as_str(), o.snapped),
            (1.0 / 3.0, "1/3", false)
        );
        let o = parse_order("2/6").unwrap();
        assert_eq!(o.fraction, "1/3");
        let o = parse_order("0.3333").unwrap();
        assert_eq!(
            (o.order, o.fraction.as_str(), o.snapped),
            (1.0 / 3.0, "1/3", true)
        );
        let o = parse_order("0.5").unwrap();
        assert_eq!(
            (o.order, o.fraction.as_str(), o.snapped),
            (0.5, "1/2", false)
        );
        let o = parse_order("2").unwrap();
        assert_eq!((o.order, o.fraction.as_str()), (2.0, "2"));
        let o = parse_order("0.667").unwrap();
        assert_eq!(o.fraction, "2/3");
        assert!(parse_order("0.37").unwrap_err().contains("3/8"));
        assert!(parse_order("1/13").unwrap_err().contains("13"));
        assert!(parse_order("0").is_err() && parse_order("-1/2").is_err());
        assert!(parse_order("16").is_err() && parse_order("x").is_err());
        assert_eq!(fraction_of(0.5).as_deref(), Some("1/2"));
        assert_eq!(fraction_of(std::f64::consts::SQRT_2), None);
    }
}
