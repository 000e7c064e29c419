//! The pages and their scripts and styles, compiled into the binary with `include_str!` (no CDN,
//! nothing read from disk at run time; the app works offline).
//!
//! Pages are served with a content security policy of `default-src 'self'`, so a page that
//! tried to load anything from elsewhere would fail in the browser tests.

use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};

use crate::error::ApiError;

/// Every embedded file: name (as under `/assets/`, pages by file name) and content.
pub const FILES: &[(&str, &str)] = &[
    ("index.html", include_str!("../assets/index.html")),
    ("fourbar.html", include_str!("../assets/fourbar.html")),
    ("cycloid.html", include_str!("../assets/cycloid.html")),
    ("knee.html", include_str!("../assets/knee.html")),
    ("leg.html", include_str!("../assets/leg.html")),
    ("style.css", include_str!("../assets/style.css")),
    ("common.js", include_str!("../assets/common.js")),
    ("fourbar.js", include_str!("../assets/fourbar.js")),
    ("cycloid.js", include_str!("../assets/cycloid.js")),
    ("knee.js", include_str!("../assets/knee.js")),
    ("leg.js", include_str!("../assets/leg.js")),
    // The four-bar page's gait target: the repository's copy of Schwartz et al. 2008 (see its
    // PROVENANCE.md beside it), served as published.
    (
        "gait/schwartz2008_sagittal_mean_sd.csv",
        include_str!("../../../data/gait/schwartz2008_normative/schwartz2008_sagittal_mean_sd.csv"),
    ),
];

const CSP: &str = "default-src 'self'; img-src 'self' data: blob:; style-src 'self' 'unsafe-inline'; frame-src 'self'";

/// The content type of a file name, and whether a browser should save it rather than show it.
pub fn content_type(name: &str) -> (&'static str, bool) {
    let ext = name.rsplit('.').next().unwrap_or("").to_ascii_lowercase();
    match ext.as_str() {
        "html" => ("text/html; charset=utf-8", false),
        "css" => ("text/css; charset=utf-8", false),
        "js" => ("text/javascript; charset=utf-8", false),
        "json" => ("application/json", false),
        "svg" => ("image/svg+xml", false),
        "png" => ("image/png", false),
        "csv" => ("text/csv; charset=utf-8", false),
        "txt" | "toml" => ("text/plain; charset=utf-8", false),
        "dxf" => ("application/dxf", true),
        "stl" => ("model/stl", true),
        _ => ("application/octet-stream", true),
    }
}

fn serve(name: &str) -> Option<Response> {
    let (_, text) = FILES.iter().find(|(n, _)| *n == name)?;
    let mut r = (*text).into_response();
    let h = r.headers_mut();
    h.insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static(content_type(name).0),
    );
    h.insert(
        header::CONTENT_SECURITY_POLICY,
        HeaderValue::from_static(CSP),
    );
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-cache"));
    Some(r)
}

/// A page by file name (`fourbar.html`).
pub fn page(name: &str) -> Response {
    serve(name).unwrap_or_else(|| not_found(name))
}

/// A script or style under `/assets/` (pages are not served there).
pub fn asset(name: &str) -> Response {
    if name.ends_with(".html") {
        return not_found(name);
    }
    serve(name).unwrap_or_else(|| not_found(name))
}

fn not_found(name: &str) -> Response {
    ApiError::new(StatusCode::NOT_FOUND, format!("no asset {name:?}")).into_response()
}
