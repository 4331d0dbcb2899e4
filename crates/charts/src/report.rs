//! `judder report`: one self-contained HTML file of a results directory.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use judder_io::ParamsDocument;
use judder_model::Params;
use judder_sweep::RatesSpec;
use judder_sweep::bands::{Interval, Peak};
use serde_json::Value;

use crate::plot::run_parallel;
use crate::{ChartError, Format, PlotOptions, Results, SimData, SweepData, ThermalData, figures};

/// How the charts are inlined in the report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ImageFormat {
    /// Base64 PNG images: look the same in every browser and in print.
    #[default]
    Png,
    /// Inline SVG: scalable; text in the viewer's DejaVu Sans, Verdana or
    /// sans-serif.
    Svg,
}

/// What goes into a report.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportOptions {
    /// Branches and size of the charts (`formats` is not used).
    pub plot: PlotOptions,
    /// How the charts are inlined.
    pub images: ImageFormat,
    /// The program making the report, e.g. `judder 0.1.0`.
    pub program: String,
}

/// Reads the results in `dir` and writes `dir/report.html` atomically;
/// returns its path.
pub fn write_report(dir: &Path, options: &ReportOptions) -> Result<PathBuf, ChartError> {
    let results = Results::load(dir)?;
    let html = render_report(&results, options, SystemTime::now())?;
    let path = dir.join("report.html");
    judder_io::atomic_write(&path, html.as_bytes())?;
    Ok(path)
}

/// The report of `results` as one HTML document with every chart inlined
/// and no external reference; `now` is the date it states it was made.
pub fn render_report(
    results: &Results,
    options: &ReportOptions,
    now: SystemTime,
) -> Result<String, ChartError> {
    let figures = figures(results, &options.plot);
    let format = match options.images {
        ImageFormat::Png => Format::Png,
        ImageFormat::Svg => Format::Svg,
    };
    let images = run_parallel(&figures, |f| f.render(format))?;

    let title = match (&results.sweep, &results.sim) {
        (Some(s), _) => format!("Hot-judder report: sweep {}", s.summary.sweep.name),
        (None, Some(s)) => format!("Hot-judder report: simulation at {} Hz", s.summary.speed_hz),
        (None, None) => format!("Hot-judder report: {}", results.dir.display()),
    };
    let mut h = String::with_capacity(1 << 20);
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    let _ = writeln!(h, "<title>{}</title>", esc(&title));
    h.push_str(STYLE);
    h.push_str("</head>\n<body>\n<main>\n");
    let _ = writeln!(h, "<h1>{}</h1>", esc(&title));

    h.push_str("<section id=\"provenance\">\n<h2>Provenance</h2>\n<table class=\"facts\">\n");
    fact(&mut h, "report", &format!("{} on {}", options.program, utc(now)));
    fact(&mut h, "results directory", &results.dir.display().to_string());
    if let Some(s) = &results.sweep {
        sweep_facts(&mut h, s, &results.dir);
    }
    if let Some(t) = &results.thermal {
        thermal_facts(&mut h, t, &results.dir);
    }
    if let Some(s) = &results.sim {
        sim_facts(&mut h, s, &results.dir);
    }
    h.push_str("</table>\n</section>\n");

    if let Some(s) = &results.sweep {
        params_table(&mut h, &s.summary.params);
        bands_table(&mut h, s);
    }
    if let Some(s) = &results.sim {
        sim_table(&mut h, s);
    }

    h.push_str("<section id=\"charts\">\n<h2>Charts</h2>\n");
    for (figure, image) in figures.iter().zip(images) {
        let _ = writeln!(h, "<figure id=\"{}\">", figure.name());
        match options.images {
            ImageFormat::Png => {
                let _ = writeln!(
                    h,
                    "<img alt=\"{}\" width=\"{}\" height=\"{}\" src=\"data:image/png;base64,{}\">",
                    esc(figure.title()),
                    figure.size().width,
                    figure.size().height,
                    base64(&image)
                );
            }
            ImageFormat::Svg => {
                let svg = String::from_utf8_lossy(&image);
                let start = svg.find("<svg").unwrap_or(0);
                h.push_str(&svg[start..]);
                h.push('\n');
            }
        }
        let _ = writeln!(
            h,
            "<figcaption><b>{}.</b> {}</figcaption>\n</figure>",
            esc(figure.title()),
            esc(figure.caption())
        );
    }
    h.push_str("</section>\n</main>\n</body>\n</html>\n");
    Ok(h)
}

const STYLE: &str = "<style>
body { margin: 0; background: #f4f4f2; color: #202020;
       font: 15px/1.45 'DejaVu Sans', Verdana, sans-serif; }
main { max-width: 1040px; margin: 0 auto; padding: 24px 20px 48px; background: #fff; }
h1 { font-size: 26px; margin: 0 0 12px; }
h2 { font-size: 20px; margin: 32px 0 10px; border-bottom: 1px solid #ccc; padding-bottom: 4px; }
table { border-collapse: collapse; width: 100%; font-size: 13.5px; }
th, td { border: 1px solid #d4d4d4; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #eeeeea; }
td.nowrap { white-space: nowrap; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.facts th { width: 22%; }
tr.changed td { background: #fff1a8; font-weight: bold; }
tr.unstable td:first-child { border-left: 4px solid #b2182b; }
p.note { color: #555; font-size: 13.5px; }
figure { margin: 24px 0; }
figure img, figure svg { max-width: 100%; height: auto; display: block; border: 1px solid #e0e0e0; }
figcaption { font-size: 13.5px; margin-top: 6px; color: #333; }
</style>
";

fn fact(h: &mut String, name: &str, value: &str) {
    let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", esc(name), esc(value));
}

fn modified(path: &Path) -> String {
    std::fs::metadata(path).and_then(|m| m.modified()).map_or_else(|_| "unknown".to_owned(), utc)
}

fn sweep_facts(h: &mut String, s: &SweepData, dir: &Path) {
    let m = &s.summary;
    let sw = &m.sweep;
    fact(h, "sweep", &format!("{} (results of {})", sw.name, m.program));
    fact(h, "sweep file SHA-256", &sw.file_sha256);
    fact(h, "results fingerprint", &sw.fingerprint);
    fact(
        h,
        "grid",
        &format!(
            "{} speeds, {}–{} Hz × {} hot-spot numbers = {} cells",
            sw.speeds, sw.speed_range_hz[0], sw.speed_range_hz[1], sw.hot_spot_numbers, m.counts.work.cells
        ),
    );
    let rates = match sw.definition.rates {
        RatesSpec::Fixed { alpha, beta } => format!("fixed: α = {alpha}, β = {beta}"),
        RatesSpec::Thermal { braking_time_s, refine } => {
            format!(
                "Section 2 thermal model at each speed (braking time {braking_time_s} s, refinement {refine})"
            )
        }
    };
    fact(h, "thermal rates", &rates);
    fact(
        h,
        "roots",
        &format!(
            "{} written; {} of {} cells certified; {} thermal roots missing from the σ region; {} branch discontinuities",
            m.counts.roots,
            m.counts.work.cells - m.counts.work.uncertified_cells,
            m.counts.work.cells,
            m.counts.work.missing_thermal_roots,
            m.counts.bands.branch_discontinuities
        ),
    );
    fact(h, "sweep finished", &modified(&dir.join("summary.json")));
    fact(
        h,
        "wall time",
        &format!(
            "{:.2} s on {} thread{}{}",
            m.run.wall_time_s,
            m.run.threads,
            if m.run.threads == 1 { "" } else { "s" },
            if m.run.resumed_units > 0 {
                format!(", {} units resumed", m.run.resumed_units)
            } else {
                String::new()
            }
        ),
    );
}

fn thermal_facts(h: &mut String, t: &ThermalData, dir: &Path) {
    let last = t.samples[t.samples.len() - 1];
    let speed = crate::figures::thermal_speed_note(t);
    fact(
        h,
        "thermal run",
        &format!(
            "{:.3} s{}; at the end: inner face {:.1} K, outer face {:.1} K, mean {:.1} K, thickness {:.6} mm",
            last.t_s,
            speed,
            last.surface_inner_k,
            last.surface_outer_k,
            last.mean_k,
            1e3 * last.thickness_m
        ),
    );
    fact(h, "thermal run written", &modified(&dir.join("thermal.csv")));
}

fn sim_facts(h: &mut String, s: &SimData, dir: &Path) {
    let m = &s.summary;
    fact(h, "simulation", &format!("{} Hz for {} s (Runge–Kutta–Gill)", m.speed_hz, m.duration_s));
    fact(h, "simulation written", &modified(&dir.join("simulation.json")));
}

/// Symbol, meaning and unit of every key of a parameter file (MODEL.md §2).
const PARAMETERS: [(&str, &str, &str, &str); 32] = [
    ("m1", "m1", "inner caliper block mass", "kg"),
    ("m2", "m2", "outer caliper block mass", "kg"),
    ("m3", "m3", "disc mass (out-of-plane)", "kg"),
    ("k1", "k1", "caliper support stiffness", "N/m"),
    ("k2", "k2", "inner–outer caliper bridge stiffness", "N/m"),
    ("k3", "k3", "disc stiffness ((1,0) mode)", "N/m"),
    ("ki", "ki", "inner pad contact stiffness", "N/m"),
    ("ko", "ko", "outer pad contact stiffness", "N/m"),
    ("c1", "c1", "support damping", "N·s/m"),
    ("c2", "c2", "bridge damping", "N·s/m"),
    ("c3", "c3", "disc damping", "N·s/m"),
    ("ci", "ci", "inner pad contact damping", "N·s/m"),
    ("co", "co", "outer pad contact damping", "N·s/m"),
    ("v", "v", "thermal expansion per contact force and revolution", "m/(N·rev)"),
    ("mu", "μ", "friction coefficient", "–"),
    ("F", "F", "pad force", "N"),
    ("r", "r", "effective friction radius", "m"),
    ("lambda", "λ", "conductivity of the disc", "W/(m·K)"),
    ("rho", "ρ", "density of the disc", "kg/m³"),
    ("c", "c", "specific heat of the disc", "J/(kg·K)"),
    ("T_inf", "T∞", "ambient and initial temperature", "K"),
    ("A", "A", "pad area", "m²"),
    ("nu0", "ν0", "kinematic viscosity of air", "m²/s"),
    ("lambda0", "λ0", "conductivity of air", "W/(m·K)"),
    ("f_pr", "f(Pr)", "rotating-disc convection coefficient", "–"),
    ("eps", "ε", "emissivity", "–"),
    ("sigma_sb", "σ_SB", "Stefan–Boltzmann constant", "W/(m²·K⁴)"),
    ("T_w", "Tw", "wall temperature for the air properties", "K"),
    ("H", "H", "disc thickness", "m"),
    ("a", "a", "linear thermal expansion coefficient", "1/K"),
    ("n_elements", "n", "elements through the thickness", "–"),
    ("kappa", "κ", "diffusivity λ/(ρc), derived", "m²/s"),
];

fn params_table(h: &mut String, params: &ParamsDocument) {
    let value = serde_json::to_value(params).unwrap_or(Value::Null);
    let paper = serde_json::to_value(ParamsDocument::full(&Params::paper())).unwrap_or(Value::Null);
    let mut rows = String::new();
    let mut changed = 0;
    for (group, table) in [("mechanical", "Table 2"), ("thermal", "Table 1")] {
        let Some(keys) = value.get(group).and_then(Value::as_object) else { continue };
        let _ = writeln!(rows, "<tr><th colspan=\"6\">{group} ({table})</th></tr>");
        // The order of MODEL.md §2, then any key the table does not know.
        let mut ordered: Vec<&String> =
            PARAMETERS.iter().filter_map(|(k, ..)| keys.get_key_value(*k).map(|(k, _)| k)).collect();
        ordered.extend(keys.keys().filter(|k| !PARAMETERS.iter().any(|(p, ..)| p == k)));
        for key in ordered {
            let v = &keys[key];
            let p = paper.get(group).and_then(|g| g.get(key));
            let differs = match (v.as_f64(), p.and_then(Value::as_f64)) {
                (Some(a), Some(b)) => (a - b).abs() > 1e-12 * b.abs().max(f64::MIN_POSITIVE),
                _ => Some(v) != p,
            };
            changed += usize::from(differs);
            let (symbol, meaning, unit) = PARAMETERS
                .iter()
                .find(|(k, ..)| k == key)
                .map_or((key.as_str(), "", ""), |&(_, s, m, u)| (s, m, u));
            let _ = writeln!(
                rows,
                "<tr{}><td>{}</td><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>",
                if differs { " class=\"changed\"" } else { "" },
                esc(symbol),
                esc(meaning),
                esc(unit),
                esc(&number(v)),
                esc(&p.map_or("–".to_owned(), number)),
                if differs { "changed" } else { "" }
            );
        }
    }
    h.push_str("<section id=\"parameters\">\n<h2>Parameters</h2>\n");
    let _ = writeln!(
        h,
        "<p class=\"note\">{}</p>",
        if changed == 0 {
            "Every value is the paper's (Tables 1 and 2).".to_owned()
        } else {
            let (values, differ) = if changed == 1 { ("value", "differs") } else { ("values", "differ") };
            format!("{changed} {values} {differ} from the paper's (highlighted).")
        }
    );
    h.push_str(
        "<table class=\"params\">\n<tr><th>symbol</th><th>meaning</th><th>unit</th><th>value</th><th>paper</th><th>vs paper</th></tr>\n",
    );
    h.push_str(&rows);
    h.push_str("</table>\n</section>\n");
}

/// A parameter value: plain between 0.001 and 100 000, else in scientific
/// notation, always the shortest text that reads back as the same number.
fn number(v: &Value) -> String {
    match v.as_f64() {
        Some(x) if v.is_u64() || v.is_i64() => format!("{x}"),
        Some(x) if x == 0.0 || (1e-3..1e5).contains(&x.abs()) => format!("{x}"),
        Some(x) => format!("{x:e}"),
        None => v.to_string(),
    }
}

fn interval_text(i: &Interval) -> String {
    let end = |v: Option<f64>, edge: &str| v.map_or(edge.to_owned(), |f| format!("{f:.4}"));
    format!("{}–{}", end(i.from_hz, "start"), end(i.to_hz, "end"))
}

fn peak_text(p: &Peak) -> String {
    format!("{:.4} 1/s at {:.4} Hz ({:.1} Hz)", p.growth_per_s, p.speed_hz, p.frequency_hz)
}

fn bands_table(h: &mut String, s: &SweepData) {
    h.push_str("<section id=\"bands\">\n<h2>Unstable bands and growth peaks</h2>\n");
    h.push_str(
        "<p class=\"note\">Every row of bands.json: for each hot-spot number n and thermal branch, the speed \
         intervals where the root is unstable (critical speeds in Hz; start/end: the interval reaches the \
         edge of the speed grid), the largest growth rate σω over the grid with its speed and judder \
         frequency, and every interior growth maximum.</p>\n",
    );
    h.push_str(
        "<table class=\"bands\">\n<tr><th>n</th><th>branch</th><th>unstable speed bands (Hz)</th>\
         <th>peak growth σω (1/s)</th><th>at speed (Hz)</th><th>judder frequency (Hz)</th>\
         <th>interior peaks: σω at speed (judder frequency)</th></tr>\n",
    );
    for band in &s.bands.bands {
        let intervals: Vec<String> = band.unstable.iter().map(interval_text).collect();
        let peaks: Vec<String> = band.peaks.iter().map(peak_text).collect();
        let num = |v: Option<f64>, digits: usize| v.map_or("–".to_owned(), |x| format!("{x:.digits$}"));
        let _ = writeln!(
            h,
            "<tr class=\"band{}\" data-hot-spots=\"{}\" data-branch=\"{}\"><td class=\"num\">{}</td><td class=\"nowrap\">{}</td>\
             <td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>",
            if band.unstable.is_empty() { "" } else { " unstable" },
            band.hot_spots,
            esc(&band.branch),
            band.hot_spots,
            esc(&band.branch),
            if intervals.is_empty() { "stable".to_owned() } else { esc(&intervals.join(", ")) },
            num(band.peak.map(|p| p.growth_per_s), 4),
            num(band.peak.map(|p| p.speed_hz), 4),
            num(band.peak.map(|p| p.frequency_hz), 1),
            esc(&peaks.join("; "))
        );
    }
    h.push_str("</table>\n</section>\n");
}

fn sim_table(h: &mut String, s: &SimData) {
    let m = &s.summary;
    h.push_str("<section id=\"simulation\">\n<h2>Simulation against the linear analysis</h2>\n");
    h.push_str("<table class=\"sim\">\n<tr><th></th><th>simulation</th><th>linear analysis (rightmost root)</th></tr>\n");
    let _ = writeln!(
        h,
        "<tr><th>growth rate σω (1/s)</th><td class=\"num\">{:.6}</td><td class=\"num\">{:.6}</td></tr>",
        m.growth_per_s, m.linear.growth_per_s
    );
    let _ = writeln!(
        h,
        "<tr><th>judder frequency (Hz)</th><td class=\"num\">{:.4}</td><td class=\"num\">{:.4}</td></tr>",
        m.peak_frequency_hz, m.linear.frequency_hz
    );
    let _ = writeln!(
        h,
        "<tr><th>hot spots</th><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
        m.hot_spots, m.linear.hot_spots
    );
    h.push_str("</table>\n</section>\n");
}

/// Escapes text for HTML content and attribute values.
fn esc(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// Standard base64 (RFC 4648, with padding).
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// A time as `YYYY-MM-DD HH:MM:SS UTC` (the proleptic Gregorian calendar,
/// H. Hinnant's civil-from-days algorithm).
fn utc(time: SystemTime) -> String {
    let secs = match time.duration_since(SystemTime::UNIX_EPOCH) {
        Ok(d) => d.as_secs() as i64,
        Err(e) => -(e.duration().as_secs() as i64),
    };
    let (days, rest) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02} UTC", rest / 3600, rest % 3600 / 60, rest % 60)
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;

    #[test]
    fn base64_of_the_rfc_4648_vectors() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (input, expected) in cases {
            assert_eq!(base64(input.as_bytes()), expected, "{input}");
        }
    }

    #[test]
    fn utc_dates() {
        assert_eq!(utc(SystemTime::UNIX_EPOCH), "1970-01-01 00:00:00 UTC");
        let t = SystemTime::UNIX_EPOCH + Duration::from_secs(951_782_400 + 3_723);
        assert_eq!(utc(t), "2000-02-29 01:02:03 UTC");
        let t = SystemTime::UNIX_EPOCH + Duration::from_secs(1_765_624_264);
        assert_eq!(utc(t), "2025-12-13 11:11:04 UTC");
    }

    #[test]
    fn parameter_numbers() {
        let n = |x: f64| number(&serde_json::json!(x));
        assert_eq!(n(1.9e6), "1.9e6");
        assert_eq!(n(9.34e-10), "9.34e-10");
        assert_eq!(n(2830.0), "2830");
        assert_eq!(n(0.22), "0.22");
        assert_eq!(number(&serde_json::json!(221)), "221");
    }

    #[test]
    fn escaping() {
        assert_eq!(esc("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
    }
}
