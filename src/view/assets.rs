//! The page, built into the binary so that `froth view` needs nothing installed.

/// (name in the URL, content type, bytes)
const ASSETS: [(&str, &str, &[u8]); 7] = [
    (
        "index.html",
        "text/html; charset=utf-8",
        include_bytes!("../../web/index.html"),
    ),
    (
        "style.css",
        "text/css; charset=utf-8",
        include_bytes!("../../web/style.css"),
    ),
    (
        "app.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/app.js"),
    ),
    (
        "npy.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/npy.js"),
    ),
    (
        "foam.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/foam.js"),
    ),
    (
        "flow.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/flow.js"),
    ),
    (
        "plot.js",
        "text/javascript; charset=utf-8",
        include_bytes!("../../web/plot.js"),
    ),
];

/// The asset called `name`: its content type and bytes.
pub fn asset(name: &str) -> Option<(&'static str, &'static [u8])> {
    ASSETS
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|&(_, t, b)| (t, b))
}
