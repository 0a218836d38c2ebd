//! The page's assets, embedded in the binary (plain HTML, CSS and JS: no
//! build step), served as one HTML document so every request is the page
//! itself or its API.

const INDEX: &str = include_str!("page/index.html");
const STYLE: &str = include_str!("page/style.css");
const SCRIPT: &str = include_str!("page/app.js");

/// The page with its style and script inlined.
pub fn html() -> String {
    INDEX
        .replacen("/*STYLE*/", STYLE, 1)
        .replacen("/*SCRIPT*/", SCRIPT, 1)
}
