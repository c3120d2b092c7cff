// One case's scene throws (a negative push): a row with its message, not the end of the study.
let st = study("slide.rhai");
st.grid(#{ push: [0.7, -1.0] });
