use super::*;
use candle_core::{DType, Device, Var};

/// The fused ops against their unfused definitions, values and gradients, in f32 and f64 (the
/// f64 path is also checked against finite differences by the model's loss tests).
#[test]
fn fused_ops_equal_their_definitions_in_both_precisions() {
    let beta = 10.0;
    let n = 257;
    let zs: Vec<f64> = (0..n).map(|i| (i as f64 - 128.0) / 50.0).collect();
    let gs: Vec<f64> = (0..n).map(|i| ((i * 37 % 101) as f64 - 50.0) / 25.0).collect();
    for dtype in [DType::F32, DType::F64] {
        let tol = if dtype == DType::F32 { 1e-5 } else { 1e-12 };
        let dev = Device::Cpu;
        let z =
            Var::from_tensor(&Tensor::new(zs.as_slice(), &dev).unwrap().to_dtype(dtype).unwrap())
                .unwrap();
        let g =
            Var::from_tensor(&Tensor::new(gs.as_slice(), &dev).unwrap().to_dtype(dtype).unwrap())
                .unwrap();
        let s = candle_nn::ops::sigmoid(&z.affine(beta, 0.0).unwrap()).unwrap();
        // Values.
        let fused_y = softplus(z.as_tensor(), beta).unwrap();
        let bz = z.affine(beta, 0.0).unwrap();
        let plain_y = (bz.relu().unwrap()
            + bz.abs()
                .unwrap()
                .neg()
                .unwrap()
                .exp()
                .unwrap()
                .affine(1.0, 1.0)
                .unwrap()
                .log()
                .unwrap())
        .unwrap()
        .affine(1.0 / beta, 0.0)
        .unwrap();
        let fused_r = softplus_reverse(g.as_tensor(), z.as_tensor(), beta).unwrap();
        let plain_r = (g.as_tensor() * &s).unwrap();
        // Gradients of a weighted sum of both, through the fused and the plain ops.
        let w = Tensor::new(gs.iter().map(|v| v * 0.3 + 1.0).collect::<Vec<_>>().as_slice(), &dev)
            .unwrap()
            .to_dtype(dtype)
            .unwrap();
        let loss = |y: &Tensor, r: &Tensor| {
            ((y * &w).unwrap().sum_all().unwrap() + r.sqr().unwrap().sum_all().unwrap()).unwrap()
        };
        let fused_grads = loss(&fused_y, &fused_r).backward().unwrap();
        let plain_grads = loss(&plain_y, &plain_r).backward().unwrap();
        let flat = |t: &Tensor| t.to_dtype(DType::F64).unwrap().to_vec1::<f64>().unwrap();
        let pairs = [
            ("softplus", flat(&fused_y), flat(&plain_y)),
            ("reverse", flat(&fused_r), flat(&plain_r)),
            ("d/dz", flat(fused_grads.get(&z).unwrap()), flat(plain_grads.get(&z).unwrap())),
            ("d/dg", flat(fused_grads.get(&g).unwrap()), flat(plain_grads.get(&g).unwrap())),
        ];
        for (what, a, b) in pairs {
            for (i, (x, y)) in a.iter().zip(&b).enumerate() {
                assert!(
                    (x - y).abs() <= tol * y.abs().max(1.0),
                    "{dtype:?} {what}[{i}]: {x} vs {y}"
                );
            }
        }
    }
}

/// The f32 exp and log1p against f64 libm over their ranges.
#[test]
fn the_f32_exp_and_log1p_are_within_3e_7_relative() {
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..=200_000 {
        let x = -87.0 + 175.0 * i as f64 / 200_000.0;
        let got = exp32(x as f32) as f64;
        let want = (x as f32 as f64).exp();
        worst.0 = worst.0.max(((got - want) / want).abs());
    }
    for i in 0..=100_000 {
        let y = i as f64 / 100_000.0;
        let y32 = y as f32;
        let got = ln_1p_unit32(y32) as f64;
        let want = (y32 as f64).ln_1p();
        if want > 0.0 {
            worst.1 = worst.1.max(((got - want) / want).abs());
        }
    }
    assert!(worst.0 < 3e-7 && worst.1 < 3e-7, "{worst:?}");
    // Tiny arguments keep their precision (no cancellation).
    let y = 1e-20f32;
    assert!(((ln_1p_unit32(y) / y) - 1.0).abs() < 1e-6);
    // Clamped, not infinite or zero, at the ends.
    assert!(exp32(-1000.0) > 0.0 && exp32(1000.0).is_finite());
}
