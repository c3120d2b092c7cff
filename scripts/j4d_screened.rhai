// J4D with fracturable units only where they are needed: a screening run with every unit
// elastic (mortar joints still crack and slide) finds the units whose stress came within
// `threshold` of their strength; the analysis then makes only those fracturable.
// `--set threshold=0.5` (default), `--set push=24*mm` (default 6 mm), `--set 'mesh=[4, 2]'`
// and `--set 'numerics=#{ … }'` as for scripts/j4d.rhai.
import "typologies" as walls;

let push = param("push", 6*mm);
let threshold = param("threshold", 0.5);
let o = #{ push: push, mesh: param("mesh", [6, 3]), numerics: param("numerics", #{}) };
let screen = scene();
walls::tu_eindhoven_test(screen, "J4D", o + #{ fracturable: [] });
let r1 = screen.run();
let hot = r1.blocks_near_strength(threshold);
print(`screening: ${hot.len()} units reached the threshold in ${r1.steps} steps`);

let s = scene();
walls::tu_eindhoven_test(s, "J4D", o + #{ fracturable: hot });
let r = s.run("analysis");
print(`J4D screened: ${r.state}, peak force ${r.peak("force_N") / 1000.0} kN`);
