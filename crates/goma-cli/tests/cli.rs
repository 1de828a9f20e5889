//! The `goma` binary as a user runs it.

mod common;

use common::{goma, temp, tiny};

#[test]
fn eval_writes_records_and_summary_identically_for_any_jobs() {
    let d = temp("jobs");
    let mut outs = Vec::new();
    for jobs in ["1", "2"] {
        let out = d.join(jobs);
        let st = goma()
            .args(["eval", "household", "--runs", "1", "--seed", "5", "--jobs", jobs, "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
        let table = String::from_utf8(st.stdout).unwrap();
        assert!(table.contains("single") && table.contains("no-comm") && table.contains("speedup"), "{table}");
        outs.push(std::fs::read(out.join("episodes.jsonl")).unwrap());
    }
    assert_eq!(outs[0], outs[1], "episodes.jsonl differs between --jobs 1 and --jobs 2");
    let text = String::from_utf8(outs[0].clone()).unwrap();
    let lines: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 125, "25 scenarios x 5 methods x 1 run");
    for key in ["domain", "scenario", "method", "run", "seed", "steps", "utterances", "cost", "success"] {
        assert!(lines[0].get(key).is_some(), "record lacks {key}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("1/summary.json")).unwrap()).unwrap();
    let nc = &summary["domains"]["household"]["methods"]["no-comm"];
    for key in
        ["episodes", "success_rate", "steps_mean", "speedup_mean", "speedup_ci95", "cost_mean", "utterances_mean"]
    {
        assert!(nc.get(key).is_some(), "summary lacks {key}");
    }
    assert_eq!(nc["speedup_ci95"].as_array().unwrap().len(), 2);
}

#[test]
fn malformed_episode_is_a_one_line_error_with_exit_code_2() {
    let d = temp("bad");
    let bad = d.join("bad_episode.json");
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(tiny()).unwrap()).unwrap();
    v["init_graph"]["edges"][2]["from_id"] = serde_json::Value::String("twelve".into());
    std::fs::write(&bad, v.to_string()).unwrap();
    let st = goma().args(["eval", "household", "--episodes"]).arg(&bad).output().unwrap();
    assert_eq!(st.status.code(), Some(2));
    let err = String::from_utf8(st.stderr).unwrap();
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].contains("bad_episode.json") && lines[0].contains("init_graph.edges[2].from_id"), "{err}");
    assert!(!err.contains("panicked"));
}

#[test]
fn unknown_method_is_refused() {
    let st = goma().args(["eval", "household", "--methods", "telepathy"]).output().unwrap();
    assert_eq!(st.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&st.stderr).contains("telepathy"));
}

#[test]
fn script_prints_one_record_per_line() {
    let d = temp("script");
    let script = d.join("s.txt");
    std::fs::write(
        &script,
        "[walk] <fridge> (21)\n\n# a comment\n[open] <fridge> (21)\n[grab] <plate> (30)\n[grab] <plate> (31)\n",
    )
    .unwrap();
    let st =
        goma().args(["household", "script", "--episode"]).arg(tiny()).arg("--script").arg(&script).output().unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let recs: Vec<serde_json::Value> =
        String::from_utf8(st.stdout).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(recs.len(), 4);
    assert_eq!(recs[2]["success"], true);
    assert_eq!(recs[2]["char1_out_edges"].as_array().unwrap().iter().filter(|e| e[0] == "HOLDS_RH").count(), 1);
    assert_eq!(recs[1]["states"]["21"], serde_json::json!(["OPEN"]));
    assert_eq!(recs[3]["success"], false);
    assert!(recs[3]["error"].as_str().unwrap().contains("is not close to <plate> (31)"));

    std::fs::write(&script, "[walk] <fridge> (21)\n[teleport] <fridge> (21)\n").unwrap();
    let st =
        goma().args(["household", "script", "--episode"]).arg(tiny()).arg("--script").arg(&script).output().unwrap();
    assert_eq!(st.status.code(), Some(2));
    let err = String::from_utf8(st.stderr).unwrap();
    assert!(err.contains("line 2") && err.contains("teleport"), "{err}");
}

/// The step lines and the record `goma ARGS` prints.
fn run_log(args: &[&str]) -> (Vec<serde_json::Value>, serde_json::Value) {
    let out = goma().args(args).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut lines: Vec<serde_json::Value> =
        String::from_utf8(out.stdout).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let record = lines.pop().unwrap();
    assert_eq!(record["steps"].as_u64().unwrap() as usize, lines.len());
    (lines, record)
}

/// The keys of a JSON object, sorted.
fn keys(v: &serde_json::Value) -> Vec<&str> {
    let mut k: Vec<&str> =
        v.as_object().unwrap_or_else(|| panic!("not an object: {v}")).keys().map(String::as_str).collect();
    k.sort_unstable();
    k
}

/// Every string in `v`, object keys included, at any depth.
fn strings(v: &serde_json::Value) -> Vec<String> {
    match v {
        serde_json::Value::String(s) => vec![s.clone()],
        serde_json::Value::Array(a) => a.iter().flat_map(strings).collect(),
        serde_json::Value::Object(o) => {
            o.iter().flat_map(|(k, v)| std::iter::once(k.clone()).chain(strings(v))).collect()
        }
        _ => Vec::new(),
    }
}

/// What every step log of either domain must be: the documented keys, named fields everywhere
/// (objects, not pairs), no Rust `Debug` text (`Fresh(Tomato)`), the true `goal`, and
/// `assistant`/`belief` present exactly when there is an assistant.
fn check_step_shape(steps: &[serde_json::Value], goal: &[String], team: bool) {
    for s in steps {
        assert_eq!(keys(s), ["assistant", "belief", "goal", "human", "messages", "scores", "state", "t"], "{s}");
        assert_eq!(keys(&s["human"]), ["action", "error", "holding"], "{s}");
        assert_eq!(s["assistant"].is_null(), !team, "{s}");
        assert_eq!(s["belief"].is_null(), !team, "{s}");
        if team {
            assert_eq!(keys(&s["assistant"]), ["action", "error", "holding"], "{s}");
        }
        assert!(s["messages"].as_array().unwrap().iter().all(|m| keys(m) == ["from", "message"]), "{s}");
        assert!(s["scores"].as_array().unwrap().iter().all(|m| keys(m) == ["score", "utterance"]), "{s}");
        let true_goal: Vec<&str> = s["goal"].as_array().unwrap().iter().map(|g| g.as_str().unwrap()).collect();
        assert_eq!(true_goal, goal, "{s}");
        for text in strings(s) {
            let debug = text.as_bytes().windows(2).any(|w| w[0] == b'(' && w[1].is_ascii_uppercase());
            assert!(!debug, "Debug-style text `{text}` in {s}");
        }
    }
}

/// The true goal of built-in household scenario `index`, as the library loads it.
fn household_goal(index: usize) -> Vec<String> {
    goma_envs::household::builtin_episodes().unwrap()[index].goal.iter().map(ToString::to_string).collect()
}

#[test]
fn household_run_logs_each_step_with_the_true_goal_and_what_the_assistant_infers() {
    let (steps, record) = run_log(&["household", "run", "--scenario", "11", "--method", "goma"]);
    assert_eq!(record["method"], "goma");
    let goal = household_goal(11);
    check_step_shape(&steps, &goal, true);
    assert!(steps[0]["messages"][0]["message"].as_str().unwrap().starts_with("request_help "), "{}", steps[0]);
    for s in steps.iter().skip(1) {
        let belief = &s["belief"];
        assert!(!belief["request"].as_array().unwrap().is_empty(), "{s}");
        let p: f64 = belief["goals"].as_array().unwrap().iter().map(|g| g["p"].as_f64().unwrap()).sum();
        assert!(p > 0.0 && p <= 1.0 + 1e-9, "goal probabilities sum to {p}: {s}");
        let progress = s["state"]["progress"].as_object().unwrap();
        assert_eq!(progress.keys().cloned().collect::<std::collections::BTreeSet<_>>(), goal.iter().cloned().collect());
    }
    // The human asks for the puddings only; watching it put apples in the fridge, the assistant
    // infers apples are part of the goal.
    assert!(
        steps.iter().any(|s| s["belief"]["inferred"]
            .as_array()
            .unwrap()
            .iter()
            .any(|p| p.as_str().unwrap().contains("apple"))),
        "no step infers the apples"
    );
    // What the human carries is named `class(id)`, as elsewhere in the household vocabulary.
    assert!(steps.iter().any(|s| s["human"]["holding"]
        .as_array()
        .unwrap()
        .iter()
        .any(|h| h.as_str().unwrap().ends_with(')'))));
    let (single, _) = run_log(&["household", "run", "--scenario", "11", "--method", "single"]);
    check_step_shape(&single, &goal, false);
    assert_eq!(keys(&single[0]), keys(&steps[0]));
}

#[test]
fn overcooked_eval_is_identical_for_any_jobs_and_reports_coldness() {
    let d = temp("oc-jobs");
    let mut outs = Vec::new();
    for jobs in ["1", "2"] {
        let out = d.join(jobs);
        let st = goma()
            .args(["eval", "overcooked", "--runs", "3", "--seed", "4", "--jobs", jobs, "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
        let table = String::from_utf8(st.stdout).unwrap();
        assert!(table.contains("heur-comm") && table.contains("cold"), "{table}");
        outs.push(std::fs::read(out.join("episodes.jsonl")).unwrap());
    }
    assert_eq!(outs[0], outs[1], "episodes.jsonl differs between --jobs 1 and --jobs 2");
    let text = String::from_utf8(outs[0].clone()).unwrap();
    let lines: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 48, "4 recipes x 4 methods x 3 runs");
    for l in &lines {
        let cost = l["steps"].as_f64().unwrap() + l["utterances"].as_f64().unwrap() + l["coldness"].as_f64().unwrap();
        assert!((l["cost"].as_f64().unwrap() - cost).abs() < 1e-9);
        assert_eq!(l["success"], serde_json::Value::Bool(true), "{l}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("1/summary.json")).unwrap()).unwrap();
    let oc = &summary["domains"]["overcooked"];
    assert!(oc["methods"]["goma"]["coldness_mean"].is_number());
    assert!(oc["tests"]["goma_vs_no-comm"]["coldness_p"].is_number());
}

#[test]
fn overcooked_levels_option_reads_a_folder_and_names_a_bad_file() {
    let d = temp("oc-levels");
    std::fs::write(d.join("a.txt"), "-t-\n/ *\n-p-\n\nSimpleTomato\n\n1 1\n").unwrap();
    let st =
        goma().args(["eval", "overcooked", "--methods", "single", "--runs", "2", "--levels"]).arg(&d).output().unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    std::fs::write(d.join("b.txt"), "-t-\n/ ?\n-p-\n\nSimpleTomato\n\n1 1\n").unwrap();
    let st = goma().args(["eval", "overcooked", "--levels"]).arg(&d).output().unwrap();
    assert_eq!(st.status.code(), Some(2));
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(err.contains("b.txt") && !err.contains("panicked"), "{err}");
}

#[test]
fn overcooked_bench_prints_json_records() {
    let st = goma()
        .args(["bench", "overcooked", "--particles", "4", "--threads", "1", "--reps", "1", "--json"])
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let v: serde_json::Value = serde_json::from_slice(&st.stdout).unwrap();
    let r = &v[0];
    for key in ["human_p50_ms", "human_p99_ms", "goma_p50_ms", "goma_p99_ms", "particles", "threads"] {
        assert!(r.get(key).is_some(), "record lacks {key}: {r}");
    }
}

#[test]
fn overcooked_run_prints_the_step_log_and_the_same_record_as_eval() {
    let d = temp("ocrun");
    let st = goma()
        .args(["eval", "overcooked", "--methods", "goma", "--runs", "2", "--seed", "3", "--out"])
        .arg(&d)
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let eval: Vec<serde_json::Value> = std::fs::read_to_string(d.join("episodes.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let expected =
        eval.iter().find(|r| r["scenario"] == "ramen" && r["method"] == "goma" && r["run"] == 1).unwrap().clone();
    let out = goma()
        .args(["overcooked", "run", "--recipe", "ramen", "--method", "goma", "--run", "1", "--seed", "3"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    // A step's fields come in the order of the step log's type, `t` first (a JSON value would
    // sort them): the lines are what the runner logged, not a re-encoding.
    assert!(text.starts_with("{\"t\":0,\"human\":{\"action\":"), "{}", &text[..40.min(text.len())]);
    let lines: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let (record, steps) = lines.split_last().unwrap();
    assert_eq!(record, &expected);
    assert_eq!(steps.len() as u64, record["steps"].as_u64().unwrap());
    check_step_shape(steps, &["Ramen".to_string()], true);
    // Holdings are named as the vocabulary names things (`tomato_fresh`, `plate`), and the
    // belief is about the human's items' stages, non-zero probabilities only.
    let held: Vec<String> = steps
        .iter()
        .flat_map(|s| strings(&s["human"]["holding"]).into_iter().chain(strings(&s["assistant"]["holding"])))
        .collect();
    assert!(held.iter().any(|h| h == "plate") && held.iter().any(|h| h.ends_with("_cooked")), "{held:?}");
    assert!(held.iter().all(|h| h == "plate" || h.contains('_')), "{held:?}");
    for s in steps {
        for (item, stages) in s["belief"]["stages"].as_object().unwrap() {
            assert!(s["state"]["stages"].get(item).is_some(), "{item} is not an item: {s}");
            let p: Vec<f64> = stages.as_object().unwrap().values().map(|p| p.as_f64().unwrap()).collect();
            assert!(p.iter().all(|&p| p > 0.0) && (p.iter().sum::<f64>() - 1.0).abs() < 1e-9, "{s}");
        }
    }
    assert!(steps.iter().any(|s| !s["scores"].as_array().unwrap().is_empty()));
    let (single, _) = run_log(&["overcooked", "run", "--recipe", "ramen", "--method", "single"]);
    check_step_shape(&single, &["Ramen".to_string()], false);
    // The same keys in both domains.
    let (household, _) = run_log(&["household", "run", "--scenario", "0", "--method", "goma"]);
    assert_eq!(keys(&household[1]), keys(&steps[1]));
    let bad = goma().args(["overcooked", "run", "--recipe", "soup"]).output().unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("soup"));
}

#[test]
fn grid_writes_each_conditions_bounds_and_names_a_bad_condition() {
    let d = temp("grid");
    let st = goma()
        .args(["grid", "--condition", "overcooked:planner=prior", "--condition", "overcooked:planner=prior,dawdle=0.3"])
        .args(["--methods", "goma,oracle", "--runs", "2", "--markdown", "--out"])
        .arg(&d)
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let table = String::from_utf8(st.stdout).unwrap();
    assert!(table.starts_with("| condition | method | cost |"), "{table}");
    assert!(table.contains("| overcooked:planner=prior,dawdle=0.3 | goma |"), "{table}");
    let grid: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("grid.json")).unwrap()).unwrap();
    let conditions = grid["conditions"].as_array().unwrap();
    assert_eq!(conditions.len(), 2);
    let bound = &conditions[1]["summary"]["bounds"]["oracle"];
    let gain = bound["gain"].as_f64().unwrap();
    let captured = bound["captured"]["goma"].as_f64().unwrap();
    let methods = &conditions[1]["summary"]["methods"];
    let nc = methods["no-comm"]["cost_mean"].as_f64().unwrap();
    assert!((captured * gain - (nc - methods["goma"]["cost_mean"].as_f64().unwrap())).abs() < 1e-9);
    assert!(bound["gain_p"].as_f64().unwrap() <= 1.0);
    // no-comm was not asked for, but the bound is measured from it: it runs and is reported.
    let records = std::fs::read_to_string(d.join("overcooked-planner=prior-dawdle=0.3/episodes.jsonl")).unwrap();
    assert_eq!(records.lines().count(), 24, "4 recipes x 3 methods x 2 runs");
    assert!(records.contains("\"no-comm\""));
    let bad = goma().args(["grid", "--condition", "overcooked:cooks=3"]).output().unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("--condition") && err.contains("unknown setting `cooks`"), "{err}");
}

/// `goma eval` with `args` and `--jobs 1` / `--jobs 2`: both `episodes.jsonl`, which must match.
fn same_for_any_jobs(tag: &str, args: &[&str]) -> String {
    let d = temp(tag);
    let mut outs = Vec::new();
    for jobs in ["1", "2"] {
        let out = d.join(jobs);
        let st = goma().args(args).args(["--jobs", jobs, "--out"]).arg(&out).output().unwrap();
        assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
        outs.push(std::fs::read_to_string(out.join("episodes.jsonl")).unwrap());
    }
    assert_eq!(outs[0], outs[1], "{args:?}: episodes.jsonl differs between --jobs 1 and --jobs 2");
    outs.swap_remove(0)
}

#[test]
fn the_new_conditions_and_goma_value_give_the_same_records_for_any_jobs() {
    let household = ["eval", "household", "--knowledge", "complementary", "--runs", "1"];
    let records =
        same_for_any_jobs("complementary", &[&household[..], &["--methods", "no-comm,goma-value,oracle"]].concat());
    assert_eq!(records.lines().count(), 75, "25 scenarios x 3 methods");
    let kitchen =
        ["eval", "overcooked", "--planner", "eager", "--runs", "1", "--methods", "no-comm,goma-value,stage-oracle"];
    let records = same_for_any_jobs("eager", &kitchen);
    assert_eq!(records.lines().count(), 12, "4 recipes x 3 methods");
}

/// Rectangles of one fill colour in an SVG: plotters writes each bar as one `<rect ... fill=C`.
fn rects_of(svg: &str, fill: &str) -> usize {
    svg.lines().filter(|l| l.starts_with("<rect") && l.contains(&format!("fill=\"{fill}\""))).count()
}

/// Width and height of an SVG's root element.
fn svg_size(svg: &str) -> (u32, u32) {
    let attr = |name: &str| -> u32 {
        let start = svg.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
        svg[start..].split('"').next().unwrap().parse().unwrap()
    };
    (attr("width"), attr("height"))
}

fn plot(args: &[&std::ffi::OsStr]) -> std::process::Output {
    goma().arg("plot").args(args).output().unwrap()
}

#[test]
fn plot_draws_fig3_as_svg_and_png_and_a_grid() {
    let d = temp("plot");
    let st = goma()
        .args(["eval", "overcooked", "--runs", "2", "--methods", "no-comm,goma,oracle", "--out"])
        .arg(&d)
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let svg_path = d.join("f.svg");
    let st = plot(&[d.as_os_str(), "--out".as_ref(), svg_path.as_os_str()]);
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    // Overcooked: speedup, cost and coldness panels, one bar per method in each.
    assert_eq!(rects_of(&svg, "#D55E00"), 3, "goma's bars");
    assert_eq!(rects_of(&svg, "#56B4E9"), 3, "no-comm's bars");
    assert_eq!(rects_of(&svg, "#BBBBBB"), 3, "oracle's grey bars");
    for text in ["speedup over single", "total cost (steps + utterances + coldness)", "coldness", "p&lt;0.001"] {
        assert!(svg.contains(text), "no {text:?} in the SVG");
    }
    for method in ["no-comm", "goma", "oracle"] {
        assert!(svg.contains(&format!("\n{method}\n")), "no label {method}");
    }

    // A significant test is marked; the default picture is DIR/fig3.svg.
    let starred = d.join("starred");
    std::fs::create_dir_all(&starred).unwrap();
    let mut summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    summary["domains"]["overcooked"]["tests"]["goma_vs_no-comm"]["cost_p"] = serde_json::json!(1e-4);
    summary["domains"]["overcooked"]["tests"]["goma_vs_no-comm"]["steps_p"] = serde_json::json!(0.003);
    std::fs::write(starred.join("summary.json"), summary.to_string()).unwrap();
    let st = plot(&[starred.as_os_str()]);
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let marked = std::fs::read_to_string(starred.join("fig3.svg")).unwrap();
    assert!(marked.contains("\n***\n") && marked.contains("\n**\n"), "no p markers");

    let png_path = d.join("f.png");
    let st = plot(&[d.as_os_str(), "--out".as_ref(), png_path.as_os_str()]);
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let png = std::fs::read(&png_path).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let be = |i: usize| u32::from_be_bytes(png[i..i + 4].try_into().unwrap());
    assert_eq!((be(16), be(20)), svg_size(&svg), "PNG and SVG of one figure differ in size");

    // A grid folder: one cost panel per condition.
    let grid = d.join("grid");
    std::fs::create_dir_all(&grid).unwrap();
    let one = |name: &str| serde_json::json!({"condition": name, "domain": "overcooked", "summary": summary["domains"]["overcooked"]});
    let doc = serde_json::json!({"conditions": [one("overcooked"), one("overcooked:planner=prior")]});
    std::fs::write(grid.join("grid.json"), doc.to_string()).unwrap();
    let st = plot(&[grid.as_os_str()]);
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let svg = std::fs::read_to_string(grid.join("grid.svg")).unwrap();
    assert_eq!(rects_of(&svg, "#D55E00"), 2, "goma's bar in each condition");
    assert!(svg.contains("overcooked:planner=prior") && svg.contains("total cost"));
}

#[test]
fn plot_names_a_bad_folder_file_or_format_with_exit_code_2() {
    let d = temp("plot-bad");
    let one_line = |st: std::process::Output, what: &str| {
        assert_eq!(st.status.code(), Some(2));
        let err = String::from_utf8(st.stderr).unwrap();
        let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
        assert_eq!(lines.len(), 1, "{err}");
        assert!(lines[0].starts_with("error: ") && lines[0].contains(what), "{err}");
    };
    one_line(plot(&[d.as_os_str()]), "no summary.json");
    one_line(plot(&[d.join("missing").as_os_str()]), "no such folder");
    std::fs::write(d.join("summary.json"), "{\"domains\": {\"overcooked\": {\"methods\": 3}}}").unwrap();
    one_line(plot(&[d.as_os_str()]), "summary.json: malformed");
    std::fs::write(d.join("summary.json"), "{\"domains\": {}}").unwrap();
    one_line(plot(&[d.as_os_str()]), "no methods to draw");
    let goma_only = r#"{"domains": {"household": {"methods": {"goma": {"speedup_mean": 1.2, "speedup_ci95": [1.0, 1.4], "cost_mean": 20}}}}}"#;
    std::fs::write(d.join("summary.json"), goma_only).unwrap();
    let st = goma().arg("plot").arg(&d).env("GOMA_FONT", d.join("no-font.ttf")).output().unwrap();
    one_line(st, "no-font.ttf: cannot read");
    assert!(plot(&[d.as_os_str()]).status.success(), "a summary without tests is drawn");
    one_line(plot(&[d.as_os_str(), "--out".as_ref(), d.join("f.gif").as_os_str()]), "unknown picture format");
}
