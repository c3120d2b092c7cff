// Loading protocols: each adds phases to a scene. Velocities in m/s, times in s.
// `nodes` is a selection map (e.g. #{ body: "beam" }); `damping` is mass-proportional (1/s).

/// Monotonic displacement-controlled pushover in x up to `target` (m) at `speed`,
/// stopping once `measure` has dropped below `drop` times its peak.
fn pushover(s, name, nodes, speed, target, measure, drop, damping) {
    let ramp = 0.05 * target / speed;
    s.phase(name, #{
        duration: target / speed + ramp / 2.0,
        move: [#{ nodes: nodes, x: speed }],
        velocity_ramp: ramp, mass_damping: damping,
        stop_when: [#{ measure: measure, drops_below: drop }]
    });
}

/// Cyclic displacement protocol in x: for each amplitude (m), `cycles` cycles
/// 0 → +a → −a → 0 at `speed`. Returns the number of phases added.
fn cyclic(s, name, nodes, amplitudes, cycles, speed, damping) {
    let k = 0;
    for a in amplitudes {
        for c in 0..cycles {
            for leg in [[a, speed], [2.0 * a, -speed], [a, speed]] {
                let ramp = 0.1 * leg[0] / speed;
                s.phase(`${name}${k}`, #{
                    duration: leg[0] / speed + ramp / 2.0,
                    move: [#{ nodes: nodes, x: leg[1] }],
                    velocity_ramp: ramp, mass_damping: damping
                });
                k += 1;
            }
        }
    }
    k
}

/// Force-controlled ramp: load `load` (from s.force or s.pressure) rises to its full
/// value over `time`.
fn force_ramp(s, name, load, time, damping) {
    s.phase(name, #{ duration: time, ramp: [#{ load: load, to: 1.0, over: time }], mass_damping: damping });
}

/// Holds everything as it is for `time`, letting the model settle.
fn settle(s, name, time, damping) {
    s.phase(name, #{ duration: time, mass_damping: damping });
}
