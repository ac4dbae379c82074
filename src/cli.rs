//! `brakevib run | presets | keys | bench | map | continue | suite`: the native command line over the core.

use std::io::Write;
use std::time::Instant;

use physics::resonance::Verdict;
use study::scenario::{Choice, Kind, Scenario, KEYS, PRESETS};
use study::{Engine, Results};

const USAGE: &str = "usage:
  brakevib run [--preset NAME] [--set KEY=VALUE]... [--json | --csv]
  brakevib bench [--preset NAME] [--set KEY=VALUE]... [--repeat N]
  brakevib map --x KEY=LO:HI:N --y KEY=LO:HI:N [--metric growth|amplitude|stick]
               [--preset NAME] [--set KEY=VALUE]... [--csv | --json]
  brakevib continue --key KEY=LO:HI [--points N] [--sweep N] [--preset NAME] [--set KEY=VALUE]...
               [--csv | --json]   (steady sliding, the Hopf point and the periodic branch)
  brakevib suite [--repeat N]    (the speed targets of stick–slip, map, spectrogram, mode coupling)
  brakevib presets        # names and one-line descriptions
  brakevib keys           # every scenario key: unit, range, default";

/// Runs the CLI; returns the process exit code.
pub fn main(args: Vec<String>) -> i32 {
    match dispatch(&args) {
        Ok(()) => 0,
        Err(msg) => {
            eprintln!("brakevib: {msg}");
            2
        }
    }
}

struct Common {
    scenario: Scenario,
    format: Format,
    repeat: usize,
}

#[derive(PartialEq)]
enum Format {
    Text,
    Json,
    Csv,
}

fn parse_common(args: &[String], bench: bool) -> Result<Common, String> {
    let mut scenario = Scenario::default();
    let mut pairs: Vec<(String, String)> = Vec::new();
    let mut format = Format::Text;
    let mut repeat = 200usize;
    let mut it = args.iter();
    let mut preset_seen = false;
    while let Some(a) = it.next() {
        let mut value = |flag: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))
        };
        match a.as_str() {
            "--preset" => {
                if preset_seen {
                    return Err("--preset given twice".into());
                }
                preset_seen = true;
                scenario = Scenario::preset(&value("--preset")?).map_err(|e| e.to_string())?;
            }
            "--set" => {
                let v = value("--set")?;
                let (k, val) = Scenario::split_pair(&v).map_err(|e| e.to_string())?;
                pairs.push((k.to_owned(), val.to_owned()));
            }
            "--json" if !bench => format = Format::Json,
            "--csv" if !bench => format = Format::Csv,
            "--repeat" if bench => {
                let v = value("--repeat")?;
                repeat = v
                    .parse()
                    .ok()
                    .filter(|n| (1..=100_000).contains(n))
                    .ok_or_else(|| format!("--repeat = `{v}`: a whole number in 1..=100000"))?;
            }
            "-h" | "--help" => return Err(USAGE.into()),
            other => return Err(format!("unknown argument `{other}`\n{USAGE}")),
        }
    }
    scenario
        .apply_pairs(pairs.iter().map(|(k, v)| (k.as_str(), v.as_str())))
        .map_err(|e| e.to_string())?;
    if args.iter().any(|a| a == "--json") && args.iter().any(|a| a == "--csv") {
        return Err("--json and --csv exclude each other".into());
    }
    Ok(Common {
        scenario,
        format,
        repeat,
    })
}

fn dispatch(args: &[String]) -> Result<(), String> {
    let (cmd, rest) = args.split_first().ok_or_else(|| USAGE.to_owned())?;
    match cmd.as_str() {
        "run" => {
            let c = parse_common(rest, false)?;
            let results = Engine::default()
                .run(&c.scenario)
                .map_err(|e| e.to_string())?;
            let out = match c.format {
                Format::Json => {
                    serde_json::to_string_pretty(&results).map_err(|e| e.to_string())? + "\n"
                }
                Format::Csv => results.series.to_csv(),
                Format::Text => text(&results),
            };
            write_out(&out)
        }
        "bench" => bench(parse_common(rest, true)?),
        "map" => map(rest),
        "continue" => continuation(rest),
        "suite" => suite(rest),
        "presets" => {
            let mut out = String::new();
            for p in PRESETS {
                out += &format!("{:<18} {}\n", p.name, p.description);
            }
            write_out(&out)
        }
        "keys" => {
            let d = Scenario::default();
            let mut out = format!(
                "{:<26} {:<8} {:<40} {:<18} {}\n",
                "key", "unit", "range", "default", "meaning"
            );
            for k in KEYS {
                let unit = if k.unit.is_empty() { "-" } else { k.unit };
                let range = match k.kind {
                    Kind::Choice(_) => k.range_text(),
                    _ if !k.unit.is_empty() => k.range_text().replace(&format!(" {}", k.unit), ""),
                    _ => k.range_text(),
                };
                out += &format!(
                    "{:<26} {:<8} {:<40} {:<18} {} — {}\n",
                    k.key,
                    unit,
                    range,
                    match k.get_text(&d) {
                        t if t.is_empty() => "(empty)".to_owned(),
                        t => t,
                    },
                    k.label,
                    k.note
                );
            }
            write_out(&out)
        }
        "-h" | "--help" | "help" => write_out(&format!("{USAGE}\n")),
        other => Err(format!("unknown command `{other}`\n{USAGE}")),
    }
}

fn write_out(s: &str) -> Result<(), String> {
    let mut o = std::io::stdout().lock();
    // A closed pipe (`| head`) is not an error worth a message.
    let _ = o.write_all(s.as_bytes());
    let _ = o.flush();
    Ok(())
}

fn text(r: &Results) -> String {
    let mut o = String::new();
    o += "Reproduction of the paper (printed → brakevib, deviation, why)\n";
    for row in &r.reproduction {
        o += &format!(
            "  {:<14} {:<44} {:>10.4} → {:>10.4} {:<5} {:>+7.2} %  {}\n",
            row.source,
            row.quantity,
            row.paper,
            row.computed,
            row.unit,
            row.deviation_percent,
            row.reason
        );
    }
    let rs = &r.response;
    o += &format!(
        "\nBlock: f_n = {:.2} Hz, ζ = {:.4}, c = {:.1} N·s/m; steps {} exact, {} accepted, {} rejected, {} RHS calls\n",
        rs.natural_frequency_hz, rs.damping_ratio, rs.damping_ns_m, rs.exact_steps, rs.steps_accepted, rs.steps_rejected, rs.rhs_evaluations
    );
    o += &format!(
        "Spectrum of the {}: resolution 1/T = {:.4} Hz, raw peak {:.4} Hz{}, analysed peak {}\n",
        rs.spectrum_signal.label(),
        rs.resolution_hz,
        rs.raw_peak_hz,
        if rs.raw_peak_round_off {
            " (round-off: the signal is constant)"
        } else if rs.raw_peak_in_first_bin {
            " (bin 1: record-length artifact)"
        } else {
            ""
        },
        rs.peak_hz.map_or("none".into(), |f| format!("{f:.3} Hz"))
    );
    o += "Modes:";
    for m in &r.modes {
        o += &format!(" {}:{:.1} Hz ({})", m.index, m.frequency_hz, m.kind);
    }
    o += "\n\nNotes\n";
    for n in &r.notes {
        o += &format!("- {}: {}\n", n.title, n.text);
    }
    o += &format!(
        "\nResonant pairs (measured excitations against the modes their force can drive; ζ_c = {})\n",
        r.scenario.compensator_damping_ratio
    );
    let mut any = false;
    for row in r
        .resonance
        .iter()
        .filter(|x| x.verdict == Verdict::Resonant)
    {
        any = true;
        o += &format!(
            "  {} {:.2} Hz ({:.3} % of the strongest peak) vs mode {} ({}) {:.2} Hz: {:+.2} %, amplification {:.2}\n",
            row.excitation,
            row.excitation_hz,
            row.relative_amplitude * 100.0,
            row.mode_index,
            row.mode_kind,
            row.mode_hz,
            row.margin_percent,
            row.amplification
        );
    }
    if !any {
        o += "  none\n";
    }
    o
}

fn bench(c: Common) -> Result<(), String> {
    let origin = Instant::now();
    let now = move || origin.elapsed().as_secs_f64() * 1e3;
    let report = study::bench::bench(
        &c.scenario,
        c.repeat,
        &brakevib::bench::slider_cases(),
        &now,
    )
    .map_err(|e| e.to_string())?;
    write_out(&(serde_json::to_string_pretty(&report).map_err(|e| e.to_string())? + "\n"))
}

/// `brakevib suite [--repeat N]`: the speed targets of the friction-vibration work
/// (`study::bench`), as JSON.
fn suite(args: &[String]) -> Result<(), String> {
    let repeat = match args {
        [] => 50,
        [flag, n] if flag == "--repeat" => n
            .parse::<usize>()
            .ok()
            .filter(|n| (1..=100_000).contains(n))
            .ok_or_else(|| format!("--repeat = `{n}`: a whole number in 1..=100000"))?,
        _ => return Err(format!("suite takes only --repeat N\n{USAGE}")),
    };
    let origin = Instant::now();
    let now = move || origin.elapsed().as_secs_f64() * 1e3;
    let report = study::bench::suite(repeat, &now).map_err(|e| e.to_string())?;
    write_out(&(serde_json::to_string_pretty(&report).map_err(|e| e.to_string())? + "\n"))
}

/// `brakevib map`: a metric over a grid of two keys, one row per point.
fn map(args: &[String]) -> Result<(), String> {
    use study::map::{Axis, Metric};
    use study::scenario::Choice;
    let (mut x, mut y, mut metric) = (None, None, Metric::Growth);
    let mut rest = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |flag: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))
        };
        match a.as_str() {
            "--x" => x = Some(Axis::parse(&value("--x")?)?),
            "--y" => y = Some(Axis::parse(&value("--y")?)?),
            "--metric" => {
                let v = value("--metric")?;
                metric = Metric::from_name(&v).ok_or_else(|| {
                    format!("--metric = `{v}`: one of {}", Metric::NAMES.join("|"))
                })?;
            }
            _ => rest.push(a.clone()),
        }
    }
    let (x, y) = match (x, y) {
        (Some(x), Some(y)) => (x, y),
        _ => return Err(format!("map needs --x and --y\n{USAGE}")),
    };
    if x.key.key == y.key.key {
        return Err(format!("--x and --y name the same key {}", x.key.key));
    }
    let c = parse_common(&rest, false)?;
    let started = Instant::now();
    let points = study::map::run_map(&c.scenario, &x, &y, metric, |done, total| {
        // A progress bar on stderr for maps that take more than a moment.
        if started.elapsed().as_secs_f64() > 0.5 || done == total {
            let w = 30 * done / total.max(1);
            eprint!("\r[{}{}] {done}/{total}", "#".repeat(w), " ".repeat(30 - w));
            if done == total {
                eprintln!();
            }
        }
    });
    let out = match c.format {
        Format::Json => {
            let v = serde_json::json!({
                "x": x.key.key,
                "y": y.key.key,
                "metric": metric.column(),
                "points": points,
            });
            serde_json::to_string_pretty(&v).map_err(|e| e.to_string())? + "\n"
        }
        _ => {
            let mut o = format!("{},{},{}\n", x.key.key, y.key.key, metric.column());
            for p in &points {
                let v = p.value.map_or("nan".to_owned(), |v| format!("{v:e}"));
                o += &format!("{},{},{v}\n", p.x, p.y);
            }
            o
        }
    };
    write_out(&out)
}

/// `brakevib continue`: steady sliding and the periodic branch over one key.
fn continuation(args: &[String]) -> Result<(), String> {
    let (mut key, mut points, mut sweep_runs) = (None, 100usize, 0usize);
    let mut rest = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |flag: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))
        };
        match a.as_str() {
            "--key" => key = Some(value("--key")?),
            "--sweep" => {
                let v = value("--sweep")?;
                sweep_runs = v
                    .parse()
                    .ok()
                    .filter(|n| (2..=1000).contains(n))
                    .ok_or_else(|| format!("--sweep = `{v}`: a whole number in 2..=1000"))?;
            }
            "--points" => {
                let v = value("--points")?;
                points = v
                    .parse()
                    .ok()
                    .filter(|n| (4..=2000).contains(n))
                    .ok_or_else(|| format!("--points = `{v}`: a whole number in 4..=2000"))?;
            }
            _ => rest.push(a.clone()),
        }
    }
    let key = key.ok_or_else(|| format!("continue needs --key KEY=LO:HI\n{USAGE}"))?;
    let mut req = study::cycles::Request::parse(&key, points)?;
    req.sweep_runs = sweep_runs;
    let c = parse_common(&rest, false)?;
    let r = study::cycles::continuation(&c.scenario, &req).map_err(|e| e.to_string())?;
    let out = match c.format {
        Format::Json => serde_json::to_string_pretty(&r).map_err(|e| e.to_string())? + "\n",
        Format::Csv => r.to_csv(),
        Format::Text => continuation_text(&r),
    };
    write_out(&out)
}

fn continuation_text(r: &study::cycles::Continuation) -> String {
    let unit = if r.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", r.unit)
    };
    let mut o = format!(
        "steady states over {}{}{}\n",
        r.key,
        if r.unit.is_empty() {
            String::new()
        } else {
            format!(" [{}]", r.unit)
        },
        if r.frozen {
            " (the braked wheel frozen at each speed, as a belt)"
        } else {
            ""
        }
    );
    o += &study::cycles::describe_equilibrium(r);
    for h in &r.hopf_points {
        o += &format!(
            "Hopf point at {:.6}{unit}: {:?}, first Lyapunov coefficient {:.6e} s/m²\n",
            h.value, h.kind, h.lyapunov_coefficient
        );
    }
    for s in &r.special {
        o += &format!("{:?} at {:.6}{unit}\n", s.kind, s.value);
    }
    if let Some(h) = r.hysteresis {
        o += &format!(
            "hysteresis: stable sliding and a stable cycle coexist from {:.6} to {:.6}{unit}\n",
            h.from, h.to
        );
    }
    if let Some(sw) = &r.sweep {
        let jumps = |pts: &[physics::cycle::sweep::SweepPoint]| {
            pts.windows(2)
                .filter(|w| w[0].has_stick != w[1].has_stick)
                .map(|w| {
                    format!(
                        "{} between {:.4} and {:.4}{unit}",
                        if w[1].has_stick {
                            "into stick–slip"
                        } else {
                            "into sliding"
                        },
                        w[0].value,
                        w[1].value
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        o += &format!("up-sweep: {}\n", jumps(&sw.up));
        o += &format!("down-sweep: {}\n", jumps(&sw.down));
    }
    o += &format!(
        "{} branch points ({}); {} revolutions\n",
        r.branch.len(),
        r.end,
        r.revolutions
    );
    o += &format!(
        "{:>14} {:>12} {:>14} {:>14} {:>10} {:>7} {:>6}\n",
        r.key, "period_s", "amplitude_m_s", "peak_m", "multiplier", "stable", "stick"
    );
    for p in &r.branch {
        o += &format!(
            "{:>14.6} {:>12.6} {:>14.6} {:>14.6e} {:>10.3e} {:>7} {:>6}\n",
            p.value,
            p.period_s,
            p.amplitude_m_s,
            p.peak_displacement_m,
            p.multipliers[1].re,
            p.stable,
            p.has_stick
        );
    }
    o
}
