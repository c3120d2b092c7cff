// The push at which the block starts to slide, by bisection (Coulomb: push = mu = 0.6).
let st = study("slide.rhai");
st.set("mu", 0.6);
st.set("duration", 0.05);
st.bisect(#{ param: "push", low: 1.0, high: 0.2, rounds: 4, holds: |r| r.peak("slide_m")[0].abs() < 1e-4 });
fn reduce(r) { let b = r.bracket("push"); r.write("bracket.txt", `${b.fails} ${b.holds}`); }
