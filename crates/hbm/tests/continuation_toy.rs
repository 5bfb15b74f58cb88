//! The arclength continuation on a scalar curve with known folds: R(x, lambda) = x^3 - 3 x - lambda, whose
//! solution curve lambda = x^3 - 3 x turns back at x = -1 (lambda = 2) and at x = 1 (lambda = -2). Swept
//! from lambda = -4 to 4 it runs up the lower branch, back along the middle one and up the upper one.
//!
//! Accuracy of the fold location: near a fold at (x_f, lambda_f) the curve is lambda = lambda_f -
//! c (x - x_f)^2 with c = 3 |x_f| = 3, and the tangent's parameter component is linear in x - x_f. For
//! points at x_f - a and x_f + b the interpolated zero of that component has weight a / (a + b), and the
//! linearly interpolated parameter misses lambda_f by c a b <= c (a + b)^2 / 4. The test checks the
//! interpolated folds against that bound (plus a margin for the cubic term) and the closed form.

use shipcargo_hbm::continuation::{
    trace, ArcPoint, ArcSettings, Corrector, ExtendedResidual, FixedPoint, Termination,
};
use shipcargo_hbm::faer::Mat;
use shipcargo_hbm::HbmError;

/// R(x, lambda) = x^3 - 3 x - lambda.
struct Cubic;

impl ExtendedResidual for Cubic {
    fn n_unknowns(&self) -> usize {
        1
    }
    fn residual(&mut self, x: &[f64], lambda: f64) -> Result<Vec<f64>, HbmError> {
        Ok(vec![x[0].powi(3) - 3.0 * x[0] - lambda])
    }
    fn jacobian(&mut self, x: &[f64], lambda: f64) -> Result<(Vec<f64>, Mat<f64>), HbmError> {
        let r = self.residual(x, lambda)?;
        Ok((r, Mat::from_fn(1, 1, |_, _| 3.0 * x[0] * x[0] - 3.0)))
    }
    fn extended_jacobian(
        &mut self,
        x: &[f64],
        lambda: f64,
    ) -> Result<(Vec<f64>, Mat<f64>, Vec<f64>), HbmError> {
        let (r, j) = self.jacobian(x, lambda)?;
        Ok((r, j, vec![-1.0]))
    }
    /// Newton from `initial`, or from x = -3 (the lower branch).
    fn solve_at(&mut self, lambda: f64, initial: Option<&[f64]>) -> Result<FixedPoint, HbmError> {
        let mut x = initial.map_or(-3.0, |v| v[0]);
        for it in 0..50 {
            let r = x.powi(3) - 3.0 * x - lambda;
            if r.abs() < 1e-13 {
                return Ok(FixedPoint {
                    x: vec![x],
                    iterations: it,
                    residual_norm: r.abs(),
                });
            }
            x -= r / (3.0 * x * x - 3.0);
        }
        Err(HbmError::input(
            "lambda",
            format!("no root found at {lambda}"),
        ))
    }
    fn scales(&mut self, _lambda: f64) -> Result<(f64, f64), HbmError> {
        Ok((1.0, 1.0))
    }
}

/// (x, lambda) of a point of the curve.
type Point = (f64, f64);

/// The real root of x^3 - 3 x - q for |q| > 2 (Cardano).
fn cardano(q: f64) -> f64 {
    let d = (q * q / 4.0 - 1.0).sqrt();
    (q / 2.0 + d).cbrt() + (q / 2.0 - d).cbrt()
}

#[test]
fn cubic_folds_at_closed_form_parameter() {
    let settings = ArcSettings {
        from: -4.0,
        to: 4.0,
        step: 0.02,
        step_min: None,
        step_max: Some(0.02),
        max_points: 5000,
        max_corrector_iterations: 15,
        tolerance: 1e-12,
        corrector: Corrector::Auto,
    };
    // (x, lambda) of every point, and the points around each fold with its interpolated parameter
    let mut points: Vec<(f64, f64)> = Vec::new();
    let mut folds: Vec<(f64, Point, Point)> = Vec::new();
    let out = trace(&mut Cubic, &settings, None, &mut |_, p: &ArcPoint| {
        if let (Some(w), Some(&prev)) = (p.fold, points.last()) {
            let lambda = prev.1 + w * (p.lambda - prev.1);
            folds.push((lambda, prev, (p.x[0], p.lambda)));
        }
        points.push((p.x[0], p.lambda));
        Ok(true)
    })
    .unwrap();
    assert_eq!(out.termination, Termination::ReachedEnd);
    let (x_end, lambda_end) = *points.last().unwrap();
    assert_eq!(lambda_end, 4.0);
    assert!((x_end - cardano(4.0)).abs() < 1e-10, "end x = {x_end}");
    assert!((points[0].0 - cardano(-4.0)).abs() < 1e-10);
    assert_eq!(folds.len(), 2, "folds {folds:?}");
    for (&(lambda, (xa, _), (xb, _)), (x_f, lambda_f)) in
        folds.iter().zip([(-1.0, 2.0), (1.0, -2.0)])
    {
        assert!(
            (xa - x_f) * (xb - x_f) <= 0.0,
            "the fold at x = {x_f} lies between {xa} and {xb}"
        );
        let h = (xb - xa).abs();
        let bound = 3.0 * h * h / 4.0 + h * h * h;
        let err = (lambda - lambda_f).abs();
        assert!(
            err <= bound && err < 1e-3,
            "fold at {lambda}, closed form {lambda_f}: error {err:.2e} above {bound:.2e} (step {h:.3e})"
        );
    }
}

#[test]
fn quadratic_fold_turns_the_branch_back() {
    /// R(x, lambda) = x^2 + lambda - 1: one fold at lambda = 1, x = 0.
    struct Quadratic;
    impl ExtendedResidual for Quadratic {
        fn n_unknowns(&self) -> usize {
            1
        }
        fn residual(&mut self, x: &[f64], lambda: f64) -> Result<Vec<f64>, HbmError> {
            Ok(vec![x[0] * x[0] + lambda - 1.0])
        }
        fn jacobian(&mut self, x: &[f64], lambda: f64) -> Result<(Vec<f64>, Mat<f64>), HbmError> {
            let r = self.residual(x, lambda)?;
            Ok((r, Mat::from_fn(1, 1, |_, _| 2.0 * x[0])))
        }
        fn extended_jacobian(
            &mut self,
            x: &[f64],
            lambda: f64,
        ) -> Result<(Vec<f64>, Mat<f64>, Vec<f64>), HbmError> {
            let (r, j) = self.jacobian(x, lambda)?;
            Ok((r, j, vec![1.0]))
        }
        fn solve_at(
            &mut self,
            lambda: f64,
            initial: Option<&[f64]>,
        ) -> Result<FixedPoint, HbmError> {
            let x = initial.map_or((1.0 - lambda).sqrt(), |v| v[0]);
            Ok(FixedPoint {
                x: vec![x],
                iterations: 0,
                residual_norm: (x * x + lambda - 1.0).abs(),
            })
        }
        fn scales(&mut self, _lambda: f64) -> Result<(f64, f64), HbmError> {
            Ok((1.0, 1.0))
        }
    }
    let settings = ArcSettings {
        from: 0.0,
        to: 2.0,
        step: 0.01,
        step_min: None,
        step_max: Some(0.01),
        max_points: 5000,
        max_corrector_iterations: 15,
        tolerance: 1e-12,
        corrector: Corrector::Plane,
    };
    let mut last: Option<(f64, f64)> = None;
    let mut fold = None;
    let out = trace(&mut Quadratic, &settings, None, &mut |_, p| {
        if let (Some(w), Some(prev)) = (p.fold, last) {
            fold = Some((prev.1 + w * (p.lambda - prev.1), prev.0, p.x[0]));
        }
        last = Some((p.x[0], p.lambda));
        Ok(true)
    })
    .unwrap();
    // past the fold the branch runs back to lambda < 0 and leaves the range [-0.2, 2.2]
    assert!(matches!(out.termination, Termination::LeftRange { parameter } if parameter < -0.2));
    let (lambda, xa, xb) = fold.expect("one fold");
    assert!(xa > 0.0 && xb < 0.0);
    // lambda = 1 - x^2: the interpolated fold misses 1 by a b <= (a + b)^2 / 4
    let bound = (xa - xb).powi(2) / 4.0;
    assert!(
        (lambda - 1.0).abs() <= bound * 1.01 && (lambda - 1.0).abs() < 1e-4,
        "fold at {lambda}, bound {bound:.2e}"
    );
}
