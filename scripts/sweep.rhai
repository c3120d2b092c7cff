// A mesh-size sweep of the small pushover wall: one analysis per size, one CSV row per
// run in sweep.csv (in the output folder).
import "typologies" as walls;
import "protocols" as protocols;

for size in [60*mm, 45*mm] {
    let s = scene();
    let w = walls::beam_wall(s, #{ length: 660*mm, courses: 6, unit_w: 220*mm, unit_h: 62*mm, thickness: 100*mm,
                                   size: size, variant: "J4D", law: "nonlinear", precompression: 0.30*MPa });
    s.phase("precompress", #{ duration: 10*ms, ramp: [#{ load: w.precompression, to: 1.0, over: 6*ms }], mass_damping: 500.0 });
    protocols::pushover(s, "push", #{ body: "beam" }, 80*mm_s, 2*mm, "force_N", 0.6, 30.0);
    let r = s.run(`size_${size * 1000.0}mm`);
    csv_row("sweep", #{ mesh_size_m: size, peak_force_N: r.peak("force_N"), steps: r.steps, dt_s: r.dt, state: r.state });
}
