//! Filter properties against independent numerical integration of the 2D filter.

use super::*;
use crate::quadrature::integrate;
use crate::testutil::mass_left_of;

fn all_filters() -> Vec<Filter> {
    let mut v: Vec<Filter> = FilterKind::ALL
        .into_iter()
        .map(|k| FilterSpec::of(k).build().unwrap())
        .collect();
    // A non-default Gaussian and a rescaled separable filter exercise the parameters.
    v.push(
        FilterSpec {
            kind: FilterKind::Gaussian,
            sigma: Some(0.8),
            radius: Some(1.7),
        }
        .build()
        .unwrap(),
    );
    v.push(
        FilterSpec {
            kind: FilterKind::Tent,
            sigma: None,
            radius: Some(1.5),
        }
        .build()
        .unwrap(),
    );
    v
}

/// `∫_{-r}^{t} g`, split at the profile knots ±r/2 and 0 so no panel straddles a kink.
fn integrate_split(g: &dyn Fn(f64) -> f64, r: f64, t: f64) -> f64 {
    [-r, -0.5 * r, 0.0, 0.5 * r, r]
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1].min(t));
            if b > a {
                integrate(&g, a, b, 1e-14)
            } else {
                0.0
            }
        })
        .sum()
}

#[test]
fn every_table_spans_exactly_zero_to_one() {
    for f in all_filters() {
        let r = f.radius();
        assert_eq!(f.cdf(-r), 0.0, "{}", f.describe());
        assert_eq!(f.cdf(r), 1.0, "{}", f.describe());
        assert_eq!(f.cdf(r) - f.cdf(-r), 1.0);
        assert_eq!(f.cdf(-10.0 * r), 0.0);
        assert_eq!(f.cdf(10.0 * r), 1.0);
    }
}

#[test]
fn every_filter_integrates_to_one_in_2d() {
    for f in all_filters() {
        let total = mass_left_of(&f, f.radius());
        assert!((total - 1.0).abs() < 1e-9, "{}: {total}", f.describe());
    }
}

#[test]
fn marginal_table_matches_2d_integration_to_1e9() {
    for f in all_filters() {
        let r = f.radius();
        for i in 0..=40 {
            let t = -r + 2.0 * r * i as f64 / 40.0 + if i % 2 == 1 { 0.013 * r } else { 0.0 };
            let t = t.min(r);
            let table = f.cdf(t);
            let numeric = mass_left_of(&f, t);
            assert!(
                (table - numeric).abs() < 1e-9,
                "{} at t={t}: table {table} vs numeric {numeric}",
                f.describe()
            );
        }
    }
}

#[test]
fn marginal_is_the_derivative_of_the_table() {
    for f in all_filters() {
        let r = f.radius();
        for i in 1..40 {
            let t = -r + 2.0 * r * i as f64 / 40.0 + 0.0071;
            let a = integrate_split(&|s| f.marginal(s), r, t);
            assert!((a - f.cdf(t)).abs() < 1e-9, "{} at {t}", f.describe());
        }
    }
}

#[test]
fn first_moment_matches_quadrature() {
    for f in all_filters() {
        let r = f.radius();
        for i in 0..=20 {
            let t = -r + 2.0 * r * i as f64 / 20.0;
            let m = integrate_split(&|s| s * f.marginal(s), r, t);
            assert!((m - f.moment(t)).abs() < 1e-9, "{} at {t}", f.describe());
        }
        // Symmetric filters have zero mean.
        assert!(f.moment(r).abs() < 1e-12);
    }
}

#[test]
fn gaussian_marginal_closed_form_matches_chord_integral() {
    let f = Gaussian::new(0.5, 1.0);
    for t in [-0.99, -0.5, 0.0, 0.3, 0.77, 0.999] {
        let h: f64 = (1.0f64 - t * t).sqrt();
        let chord = integrate(&|s| f.evaluate(t, s), -h, h, 1e-15);
        assert!((chord - f.marginal(t)).abs() < 1e-12);
    }
}

#[test]
fn invalid_parameters_are_rejected() {
    let bad = [
        FilterSpec {
            kind: FilterKind::Gaussian,
            sigma: Some(0.0),
            radius: None,
        },
        FilterSpec {
            kind: FilterKind::Gaussian,
            sigma: Some(f64::NAN),
            radius: None,
        },
        FilterSpec {
            kind: FilterKind::Gaussian,
            sigma: None,
            radius: Some(-1.0),
        },
        FilterSpec {
            kind: FilterKind::Box,
            sigma: None,
            radius: Some(f64::INFINITY),
        },
        FilterSpec {
            kind: FilterKind::Box,
            sigma: Some(0.5),
            radius: None,
        },
        FilterSpec {
            kind: FilterKind::Mitchell,
            sigma: None,
            radius: Some(100.0),
        },
    ];
    for spec in bad {
        assert!(spec.build().is_err(), "{spec:?} should be rejected");
    }
    assert!("lanczos".parse::<FilterKind>().is_err());
    assert_eq!(
        "mitchell".parse::<FilterKind>().unwrap(),
        FilterKind::Mitchell
    );
}

/// `FilterSpec::checked` refuses exactly what `build` refuses, with the same error, and keeps
/// the request as given (the front ends build the filter again from it later).
#[test]
fn checked_requests_are_refused_as_build_refuses_them() {
    for kind in FilterKind::ALL {
        for (sigma, radius) in [
            (None, None),
            (Some(0.3), None),
            (None, Some(0.0)),
            (None, Some(9.0)),
            (Some(f64::NAN), Some(1.0)),
            (Some(0.001), Some(2.0)),
        ] {
            let spec = FilterSpec {
                kind,
                sigma,
                radius,
            };
            match (FilterSpec::checked(kind, sigma, radius), spec.build()) {
                (Ok(checked), Ok(_)) => assert_eq!(checked, spec),
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()), // NaN ≠ NaN
                (a, b) => panic!("{kind:?} {sigma:?} {radius:?}: {a:?} against {:?}", b.err()),
            }
        }
    }
}

#[test]
fn non_negativity_matches_a_dense_scan_of_the_marginal() {
    // `is_non_negative` finds each piece's minimum in closed form; a scan of the marginal at
    // 4001 points must agree (Mitchell's negative lobe is −0.035 near |x| = 1.4, far above
    // the scan's spacing).
    for f in all_filters() {
        let r = f.radius();
        let least = (0..=4000)
            .map(|i| f.marginal(-r + 2.0 * r * f64::from(i) / 4000.0))
            .fold(f64::INFINITY, f64::min);
        assert_eq!(
            f.is_non_negative(),
            least >= 0.0,
            "{} {least}",
            f.describe()
        );
    }
    let kinds = FilterKind::ALL.map(|k| FilterSpec::of(k).build().unwrap().is_non_negative());
    assert_eq!(kinds, [true, true, true, false]);
}
