//! The two-lane CG gives each lane what the one-lane CG gives, and solves the system.

use cagelab_field::solve::{pcg, System};
use cagelab_field::solve_pair::pcg_pair;

/// The 7-point Laplacian on an n³ block of unknowns, Dirichlet 0 outside (diag 6, couplings −1),
/// and the extra `shift` on the diagonal of every 7th row (boundary rows of an embedded grid).
fn block(n: usize) -> System {
    let id = |i: usize, j: usize, k: usize| (i + n * (j + n * k)) as u32;
    let mut nbr = vec![[u32::MAX; 6]; n * n * n];
    let mut diag = vec![6.0; n * n * n];
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let u = id(i, j, k) as usize;
                let c = [i, j, k];
                for (d, slot) in nbr[u].iter_mut().enumerate() {
                    let a = d / 2;
                    let mut o = c;
                    if d % 2 == 0 {
                        if c[a] == 0 {
                            continue;
                        }
                        o[a] -= 1;
                    } else {
                        if c[a] + 1 == n {
                            continue;
                        }
                        o[a] += 1;
                    }
                    *slot = id(o[0], o[1], o[2]);
                }
                if u.is_multiple_of(7) {
                    diag[u] += 3.5;
                }
            }
        }
    }
    System { rhs: vec![0.0; diag.len()], nbr, diag }
}

#[test]
fn lanes_equal_single_solves_and_solve_the_system() {
    let mut sys = block(14);
    let n = sys.len();
    let mut s = 7u64;
    let mut rnd = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    // Lane 1 much easier than lane 0 (one spike), so it converges first and is frozen.
    let b0: Vec<f64> = (0..n).map(|_| rnd()).collect();
    let mut b1 = vec![0.0; n];
    b1[n / 2] = 1.0;
    let pair: Vec<[f64; 2]> = (0..n).map(|u| [b0[u], b1[u]]).collect();
    let two = pcg_pair(&sys, &pair, 1e-10, 1000);
    for (l, b) in [b0, b1].into_iter().enumerate() {
        sys.rhs = b.clone();
        let one = pcg(&sys, vec![0.0; n], 1e-10, 1000, &mut |_| {});
        assert_eq!(one.iterations, two.iterations[l], "lane {l}");
        let d = one.x.iter().zip(&two.x).map(|(a, p)| (a - p[l]).abs()).fold(0.0, f64::max);
        assert!(d <= 1e-14, "lane {l}: max |pcg − pcg_pair| = {d:e}");
        // ‖b − A x‖ / ‖b‖ from the matrix itself.
        let mut r2 = 0.0;
        for (u, bu) in b.iter().enumerate() {
            let mut ax = sys.diag[u] * two.x[u][l];
            for &v in &sys.nbr[u] {
                if v != u32::MAX {
                    ax -= two.x[v as usize][l];
                }
            }
            r2 += (bu - ax).powi(2);
        }
        let rel = r2.sqrt() / b.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(rel <= 1e-9, "lane {l}: residual {rel:e}");
    }
    assert!(two.iterations[1] < two.iterations[0], "{:?}", two.iterations);
}
