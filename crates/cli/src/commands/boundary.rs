//! `judder boundary`: the stability boundary of one thermal root in the
//! (speed, parameter) plane.

use std::path::PathBuf;
use std::time::Instant;

use judder_design::{Boundary, BoundaryRequest, Side, trace};
use judder_det::Branch;
use judder_model::{Group, ParamKey};
use judder_results::format::engineering;
use judder_results::{
    BOUNDARY_CSV, BOUNDARY_JSON, BOUNDARY_RUN, BOUNDARY_SCHEMA_VERSION, BoundaryDoc, CriticalSpeedDoc,
    CurveDoc, FoldDoc, RunWriter, SHADING_VALUES, ShadingDoc, SliceDoc,
};

use super::{ParamsArg, print_json};
use crate::failure::{Failure, InputContext};
use crate::output::{out, outln};
use crate::table::Table;

/// The stability boundary σ = 0 of one thermal root in the (speed, parameter) plane.
///
/// For hot-spot number N and the anti-phase (or in-phase) root, traces every critical speed for
/// every value of the parameter in [--from, --to] by pseudo-arclength continuation (predictor
/// along the analytic tangent, Newton corrector on σ(f, θ) = 0), seeded by certified scans of the
/// speed at 9 values of the parameter; folds, where the boundary turns back in the parameter (a
/// band appears or vanishes), are followed. Each point has its unstable side: "above" (σ > 0 just
/// above that speed: a band's onset) or "below" (its end). Prints the critical speeds at the
/// scanned values and the folds; with --out DIR writes DIR/boundary.csv
/// (param_value,speed_hz,branch,side,curve), DIR/boundary.json (with the
/// unstable speeds at 121 parameter values, for the chart) and, with --plot, the chart
/// DIR/charts/boundary.svg and .png (speed on x, the parameter on y, the unstable side shaded,
/// folds ringed, the parameter set's value dashed; `judder plot DIR` draws it too).
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Hot-spot number N.
    #[arg(long, value_name = "N")]
    hot_spots: i64,
    /// The parameter on the vertical axis, a registry key: mechanical.ki, mechanical.c1,
    /// rates.beta, … (`judder params` lists them).
    #[arg(long, value_name = "KEY")]
    param: String,
    /// Smallest value of the parameter, SI.
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    from: f64,
    /// Largest value of the parameter, SI.
    #[arg(long, value_name = "B", allow_negative_numbers = true)]
    to: f64,
    /// The thermal root whose boundary is traced: anti-phase or in-phase.
    #[arg(long, value_name = "BRANCH", default_value = "anti-phase")]
    branch: String,
    /// Lowest rotation speed, Hz.
    #[arg(long, value_name = "HZ", default_value_t = 10.0)]
    speed_from: f64,
    /// Highest rotation speed, Hz.
    #[arg(long, value_name = "HZ", default_value_t = 100.0)]
    speed_to: f64,
    /// Expansion rate α of Eq. (9). Default 1 (also `--set rates.alpha=X`).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    alpha: Option<f64>,
    /// Shrinkage rate β of Eq. (9). Default 1 (also `--set rates.beta=Y`).
    #[arg(long, value_name = "Y", allow_negative_numbers = true)]
    beta: Option<f64>,
    #[command(flatten)]
    params: ParamsArg,
    /// Write boundary.csv and boundary.json into DIR.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Also draw the chart into DIR/charts/ (needs --out).
    #[arg(long, requires = "out")]
    plot: bool,
    /// Print boundary.json's content as JSON.
    #[arg(long)]
    json: bool,
}

fn key(name: &str) -> Result<ParamKey, Failure> {
    let key = ParamKey::ALL.iter().copied().find(|k| k.info().key == name).ok_or_else(|| {
        Failure::Input(anyhow::anyhow!("unknown parameter {name:?} (`judder params` lists every key)"))
    })?;
    if key.group() == Group::Thermal {
        return Err(anyhow::anyhow!(
            "{name} does not enter the characteristic matrix (it acts through α, β): pick a \
             mechanical parameter or rates.alpha / rates.beta"
        ))
        .input();
    }
    Ok(key)
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let started = Instant::now();
    let params = args.params.load()?;
    let rates = args.params.rates(args.alpha, args.beta)?;
    let hot_spots = super::roots::hot_spots(args.hot_spots)?;
    let key = key(&args.param)?;
    let branch = match Branch::from_name(&args.branch) {
        Some(b) if b.is_thermal() => b,
        _ => {
            return Err(anyhow::anyhow!("--branch must be anti-phase or in-phase, got {:?}", args.branch))
                .input();
        }
    };
    for (what, value) in [("--from", args.from), ("--to", args.to)] {
        key.info().rule.check(key, value).map_err(|e| anyhow::anyhow!("{what}: {e}")).input()?;
    }
    let request = BoundaryRequest {
        params: params.mechanical,
        rates,
        hot_spots,
        branch,
        key,
        range: (args.from, args.to),
        speed_range_hz: (args.speed_from, args.speed_to),
    };
    let boundary = trace(&request).input()?;
    let doc = document(args, &request, &boundary, &params, started)?;
    if let Some(dir) = &args.out {
        let _lock = super::lock(dir, "judder boundary")?;
        let runtime = |e: judder_results::ResultsError| Failure::Runtime(e.into());
        let mut run = RunWriter::begin(dir, BOUNDARY_RUN).map_err(runtime)?;
        run.csv(BOUNDARY_CSV, &boundary.rows(branch)).map_err(runtime)?;
        run.json(BOUNDARY_JSON, &doc).map_err(runtime)?;
        run.finish(&format!("N {hot_spots} {} {} {} to {}", branch.name(), args.param, args.from, args.to))
            .map_err(runtime)?;
    }
    if args.json {
        print_json(&doc)?;
    } else {
        print_summary(&doc)?;
        if let Some(dir) = &args.out {
            outln!("wrote {} and {}", dir.join(BOUNDARY_CSV).display(), dir.join(BOUNDARY_JSON).display())?;
        }
    }
    if let (true, Some(dir)) = (args.plot, &args.out) {
        super::plot::after_sweep(dir, !args.json)?;
    }
    Ok(())
}

fn document(
    args: &Args,
    request: &BoundaryRequest,
    boundary: &Boundary,
    params: &judder_model::Params,
    started: Instant,
) -> Result<BoundaryDoc, Failure> {
    let key = request.key;
    let base_value = key.of_mechanical(&params.mechanical).or_else(|| key.of_rates(&request.rates));
    let slices = boundary
        .slices
        .iter()
        .map(|&value| {
            let speeds =
                boundary.critical_speeds_at(request, value).map_err(|e| Failure::Runtime(e.into()))?;
            Ok(SliceDoc {
                param_value: value,
                critical_speeds: speeds
                    .into_iter()
                    .map(|(speed_hz, side)| CriticalSpeedDoc { speed_hz, side: side.name().to_owned() })
                    .collect(),
            })
        })
        .collect::<Result<_, Failure>>()?;
    let (a, b) = request.range;
    let shading = (0..SHADING_VALUES)
        .map(|j| {
            let value = if j + 1 == SHADING_VALUES {
                b
            } else {
                a + (b - a) * j as f64 / (SHADING_VALUES - 1) as f64
            };
            let intervals =
                boundary.unstable_speeds_at(request, value).map_err(|e| Failure::Runtime(e.into()))?;
            Ok(ShadingDoc {
                param_value: value,
                unstable_hz: intervals.map(|v| v.into_iter().map(|(f0, f1)| [f0, f1]).collect()),
            })
        })
        .collect::<Result<_, Failure>>()?;
    Ok(BoundaryDoc {
        schema_version: BOUNDARY_SCHEMA_VERSION,
        program: format!("judder {}", env!("CARGO_PKG_VERSION")),
        hot_spots: request.hot_spots,
        branch: request.branch.name().to_owned(),
        param: args.param.clone(),
        unit: key.info().unit.to_owned(),
        range: [request.range.0, request.range.1],
        base_value,
        speed_range_hz: [request.speed_range_hz.0, request.speed_range_hz.1],
        params: judder_io::ParamsDocument::full(params),
        rates: [request.rates.alpha, request.rates.beta],
        curves: boundary
            .curves
            .iter()
            .map(|c| CurveDoc { points: c.points.len(), ends: Boundary::end_names(c) })
            .collect(),
        folds: boundary
            .folds
            .iter()
            .map(|f| FoldDoc { param_value: f.param_value, speed_hz: f.speed_hz })
            .collect(),
        slices,
        shading,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

fn print_summary(doc: &BoundaryDoc) -> Result<(), Failure> {
    let unit = if doc.unit == "-" { String::new() } else { format!(" {}", doc.unit) };
    outln!(
        "N = {} {}: σ = 0 over {} from {} to {}{unit}, {} to {} Hz: {} curve{}, {} fold{}",
        doc.hot_spots,
        doc.branch,
        doc.param,
        engineering(doc.range[0], 6),
        engineering(doc.range[1], 6),
        engineering(doc.speed_range_hz[0], 6),
        engineering(doc.speed_range_hz[1], 6),
        doc.curves.len(),
        if doc.curves.len() == 1 { "" } else { "s" },
        doc.folds.len(),
        if doc.folds.len() == 1 { "" } else { "s" },
    )?;
    let mut table =
        Table::new(&[&format!("{}{unit}", doc.param), "critical speeds Hz (band begins ↑ / ends ↓)"]);
    for slice in &doc.slices {
        let speeds: Vec<String> = slice
            .critical_speeds
            .iter()
            .map(|c| {
                format!(
                    "{}{}",
                    engineering(c.speed_hz, 7),
                    if c.side == Side::Above.name() { "↑" } else { "↓" }
                )
            })
            .collect();
        table.row(vec![
            engineering(slice.param_value, 6),
            if speeds.is_empty() { "none".into() } else { speeds.join("  ") },
        ]);
    }
    out!("{}", table.render())?;
    for fold in &doc.folds {
        outln!(
            "fold: the boundary turns back at {} = {}{unit}, {} Hz",
            doc.param,
            engineering(fold.param_value, 6),
            engineering(fold.speed_hz, 6)
        )?;
    }
    Ok(())
}
