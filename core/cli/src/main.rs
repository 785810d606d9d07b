//! `cagelab` — the native command-line tool. Each subcommand lives in its own module under
//! `cmd/`; `main` only dispatches. Errors print one clear line to stderr and exit non-zero.

mod args;
mod cmd;

use args::Args;

/// (name, one-line usage, entry point)
type Command = (&'static str, &'static str, fn(Args) -> Result<(), String>);

const COMMANDS: &[Command] = &[
    ("info", "cagelab info MESH                      counts, bbox, closed, manifold, genus", cmd::info::run),
    ("skeleton", "cagelab skeleton MESH -o OUT.{skel,cg,tgf} [--resolution N --prune S]  automatic curve skeleton", cmd::skeleton::run),
    ("bending", "cagelab bending MESH SKELETON -o BN.txt [--smooth S --threshold T --extrema|--steepest]  suggest bending nodes", cmd::bending::run),
    ("weights", "cagelab weights --coords mvc|green|qmvc|harmonic MESH CAGE -o W.txt  bind MESH to CAGE, write the weight file", cmd::weights::run),
    ("deform", "cagelab deform --coords mvc|green|qmvc|harmonic MESH CAGE DEFORMED_CAGE -o OUT.obj  pose MESH with a deformed cage", cmd::deform::run),
    ("trace", "cagelab trace MESH SKELETON POINTS.txt -o HITS.txt [--spacing H --max-unknowns N]  trace points to the skin along the guiding field", cmd::trace::run),
    ("section", "cagelab section MESH SKELETON --node I [--radius-frac 0.2 --seeds 20] -o G.txt  cutting-section points G_p", cmd::section::run),
    ("export-gltf", "cagelab export-gltf --coords mvc|green|qmvc|harmonic|none MESH CAGE ANIM.txt -o OUT.glb [--interp linear|smooth --with-cage --no-normals]  animation as glTF morph targets", cmd::export_gltf::run),
    ("cage", "cagelab cage MESH [--skeleton F] [--bending F.txt|auto|none] [--sides N] [--symmetry auto|off] [--stage base|pre|final --proxy-faces N --loose-above 2.0 --max-vertices 120] -o CAGE.{obj,off,ply} [--report R.json]  skeleton-driven cage (final: exit 0 only when VALID)", cmd::cage::run),
    ("anim-frames", "cagelab anim-frames --coords mvc|green|qmvc|harmonic|none MESH CAGE ANIM.txt --format obj|ply --prefix P -o DIR  one file per keyframe (character + cage)", cmd::anim_frames::run),
    ("table", "cagelab table DIR [--jobs N --proxy-faces 50000] -o TABLE.{md,csv}  Auto cage on every mesh in DIR, one row each (Table 4.1 + validity)", cmd::table::run),
    ("validate", "cagelab validate MESH CAGE [--clearance 1e-4 --genus G --report R.json]  is CAGE a VALID cage for MESH (exit 0 only if so)", cmd::validate::run),
];

fn usage() -> String {
    let mut s = String::from("usage: cagelab <command> [args]\n\ncommands:\n");
    for (_, u, _) in COMMANDS {
        s.push_str("  ");
        s.push_str(u);
        s.push('\n');
    }
    s
}

fn main() {
    let mut argv: Vec<String> = std::env::args().skip(1).collect();
    if argv.is_empty() || argv[0] == "-h" || argv[0] == "--help" {
        print!("{}", usage());
        std::process::exit(if argv.is_empty() { 2 } else { 0 });
    }
    let name = argv.remove(0);
    let Some((_, _, run)) = COMMANDS.iter().find(|(n, _, _)| *n == name) else {
        eprintln!("cagelab: unknown command `{name}`\n\n{}", usage());
        std::process::exit(2);
    };
    let result = Args::parse(argv).and_then(run);
    if let Err(msg) = result {
        eprintln!("cagelab {name}: {msg}");
        std::process::exit(1);
    }
}
