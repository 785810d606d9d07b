//! Every shared mesh with a TGF rig: seeds on circles at every (resampled) skeleton node trace
//! to the skin; ≥ 99 % reach it, ≥ 95 % of hits are closer to their own limb's bones than to any
//! other limb's, hits lie on M within 1e-6·diag, f increases strictly along every line.
mod common;

use cagelab_field::{Field, FieldOptions, FieldWarning};

fn check(name: &str) {
    let Some((mesh, skel)) = common::load_model(name) else { return };
    let field = Field::build(&mesh, &skel, &FieldOptions::default(), &mut |_| {}).unwrap();
    let st = field.stats();
    for w in field.warnings() {
        println!("{name}: warning: {w}");
    }
    let rep = common::limb_check(&field, 0.2, 20);
    let reach = rep.reached as f64 / rep.traces as f64;
    let own = rep.own_limb as f64 / rep.reached.max(1) as f64;
    println!(
        "{name}: h {:.4} (wanted {:.4}), {} unknowns, CG {} it; {} nodes × 20 seeds: reached {:.2} %, own limb {:.2} %, \
         max hit distance to M {:.1e}·diag, non-monotone lines {}",
        st.h,
        st.h_wanted,
        st.unknowns,
        st.cg_iterations,
        rep.nodes,
        100.0 * reach,
        100.0 * own,
        rep.max_surface_dist / field.bbox_diagonal(),
        rep.monotone_violations
    );
    assert!(reach >= 0.99, "{name}: reach {reach}");
    assert!(own >= 0.95, "{name}: own limb {own}");
    assert!(rep.max_surface_dist <= 1e-6 * field.bbox_diagonal());
    assert_eq!(rep.monotone_violations, 0, "{name}: f not increasing along some line");
}

#[test]
fn animal() {
    check("animal");
}
#[test]
fn arm() {
    check("arm");
}
#[test]
fn cheburashka() {
    check("cheburashka");
}
#[test]
fn cow() {
    check("cow");
}
#[test]
fn elephant() {
    check("elephant");
    let Some((mesh, skel)) = common::load_model("elephant") else { return };
    let field = Field::build(&mesh, &skel, &FieldOptions { max_unknowns: 50_000, ..Default::default() }, &mut |_| {})
        .unwrap();
    // Joints 7 and 20 (1-based) sit just outside the skin: warned about and moved inside.
    assert!(field.warnings().contains(&FieldWarning::NodesProjected(vec![6, 19])), "{:?}", field.warnings());
    let text: Vec<String> = field.warnings().iter().map(|w| w.to_string()).collect();
    assert!(text.iter().any(|t| t.contains("7, 20")), "{text:?}");
    for i in [6, 19] {
        let p = field.skeleton().nodes[i];
        assert!(field.mesh_query().winding_number(p) > 0.5, "node {} still outside", i + 1);
        assert!(field.max_ball_radius(p) > 0.0);
    }
}
