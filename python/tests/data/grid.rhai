// Six cases of the sliding block: friction × push, with a table of the slides.
let st = study("slide.rhai");
st.set("duration", param("duration", 0.05));
st.grid(#{ mu: [0.3, 0.6], push: [0.2, 0.45, 0.7] });
fn reduce(r) {
    r.write("page.md", table([["mu", r.param("mu")], ["push", r.param("push")], ["slide (m)", r.peak("slide_m")]]));
}
