//! Exact squared Euclidean distance transform on the voxel grid (Felzenszwalb & Huttenlocher
//! 2012): separable 1D lower envelopes of parabolas, O(#cells). Distances are in cells, from each
//! inside cell centre to the nearest outside cell centre.

use super::voxelize::Grid;

/// Squared distance (cells²) to the nearest cell with `inside == 0`; 0 on outside cells.
pub fn squared_edt(g: &Grid, inside: &[u8]) -> Vec<f64> {
    let inf = 1e20;
    let mut d: Vec<f64> = inside.iter().map(|&v| if v != 0 { inf } else { 0.0 }).collect();
    let [nx, ny, nz] = g.dims;
    let n = nx.max(ny).max(nz);
    let (mut f, mut out) = (vec![0.0; n], vec![0.0; n]);
    let (mut v, mut z) = (vec![0usize; n], vec![0.0; n + 1]);
    for axis in 0..3 {
        let len = g.dims[axis];
        let stride = [1, nx, nx * ny][axis];
        let (o1, o2) = [(1, 2), (0, 2), (0, 1)][axis];
        for u in 0..g.dims[o1] {
            for w in 0..g.dims[o2] {
                let mut ijk = [0usize; 3];
                ijk[o1] = u;
                ijk[o2] = w;
                let base = g.index(ijk[0], ijk[1], ijk[2]);
                for i in 0..len {
                    f[i] = d[base + i * stride];
                }
                dt1(&f[..len], &mut out[..len], &mut v, &mut z);
                for i in 0..len {
                    d[base + i * stride] = out[i];
                }
            }
        }
    }
    d
}

fn dt1(f: &[f64], out: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    let mut k = 0usize;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        loop {
            let p = v[k];
            let s = ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
            if s <= z[k] && k > 0 {
                k -= 1;
                continue;
            }
            if s <= z[k] {
                // k == 0: replace
                v[0] = q;
                z[0] = f64::NEG_INFINITY;
                z[1] = f64::INFINITY;
                break;
            }
            k += 1;
            v[k] = q;
            z[k] = s;
            z[k + 1] = f64::INFINITY;
            break;
        }
    }
    k = 0;
    for q in 0..n {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let p = v[k];
        let dq = q as f64 - p as f64;
        out[q] = dq * dq + f[p];
    }
}
