//! The crate as a library: the paper's mixture built in code (no scene file), run between
//! a hot and a cold bath line, then its profiles and pressure read from the result.
//!
//! `cargo run --release --example mixture_in_code` (about 5 s; `-- quick` runs 1 % of
//! it, as the test of the documented examples does).

use granular_edmd::core::engine::Control;
use granular_edmd::io::scene::{BathLine, Scene, SignMode, Species};
use granular_edmd::run::{RunOptions, run_scene};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let species =
        |name: &str, radius: f64, count| Species::new(name, radius, radius.powi(3), count);
    // 1176 small and 120 large disks in a 160 × 160 box (ν = 0.2032), as in the paper.
    let mut scene = Scene::new(
        "mixture-in-code",
        [160.0, 160.0],
        vec![species("small", 1.0, 1176), species("large", 2.0, 120)],
    )?;
    scene.restitution = 0.95;
    let line = |z, temperature| BathLine {
        z,
        temperature,
        sign: SignMode::Random,
    };
    scene.lines = vec![line(30.0, 3.0), line(110.0, 1.0)];
    scene.reset_distance = 2.0;
    let quick = std::env::args().nth(1).as_deref() == Some("quick");
    let scale = if quick { 100 } else { 1 };
    scene.warmup_collisions = 1_000_000 / scale;
    scene.collisions = 4_000_000 / scale;
    scene.slices = 20;
    // The same checks as a scene file: a mistake names its field.
    let scene = scene.check()?;

    let out = run_scene(&scene, RunOptions::default(), &mut Control::none())?;

    println!("Z      ρ_L/⟨ρ_L⟩   τ_L      n_L T_L    P_zz (all)");
    for r in out.profiles.iter().filter(|r| r.species == "large") {
        println!(
            "{:5.1}  {:6.3}      {:7.4}  {:8.5}   {:.5} ± {:.5}",
            r.z_paper, r.density_rel, r.temperature, r.n_t, r.p_zz, r.p_zz_se
        );
    }
    let s = &out.summary;
    let p = &s.pressure;
    println!(
        "pressure tensor: P_xx = {:.5} ± {:.5}, P_zz = {:.5} ± {:.5}, P_xz = {:.1e} ± {:.1e}",
        p.total.xx.mean,
        p.total.xx.se,
        p.total.zz.mean,
        p.total.zz.se,
        p.total.xz.mean,
        p.total.xz.se
    );
    println!(
        "collisional part of P_zz: {:.1} %",
        100.0 * p.collisional.zz.mean / p.total.zz.mean
    );
    for (pair, f) in &s.collision_frequency {
        println!(
            "collision frequency {pair}: {:.4} ± {:.4} per τ0",
            f.mean, f.se
        );
    }
    println!(
        "{} collisions in {:.1} s; energy budget residual {:.1e}",
        s.collisions, s.wall_seconds, s.energy.relative_residual
    );
    Ok(())
}
