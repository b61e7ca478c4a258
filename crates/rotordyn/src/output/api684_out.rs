//! Output of an API 684 assessment: peaks with amplification factors and separation margins,
//! probe limits and close clearances as text tables; the unbalance JSON that carries it.

use super::table::{fixed, render};
use crate::analysis::api684::Api684Report;
use crate::analysis::unbalance::UnbalanceResult;

/// "pass" or "FAIL".
fn verdict(pass: bool) -> String {
    if pass { "pass" } else { "FAIL" }.to_string()
}

/// Plain-text tables of an API 684 report.
pub fn report_table(r: &Api684Report) -> String {
    let mut out = format!(
        "API 684: operating range {:.0}–{:.0} rpm, response scaled ×{:.4} to the analysis unbalance {:.4e} kg·m, A_vl = {:.2} µm pk-pk\n\n",
        r.n_min_rpm, r.n_mc_rpm, r.scale, r.analysis_unbalance_kg_m, r.vibration_limit_um_pkpk
    );
    let rows: Vec<Vec<String>> = r
        .peaks
        .iter()
        .map(|p| {
            let af = match (p.amplification_factor, p.at_sweep_end) {
                (Some(af), _) => fixed(af, 2),
                (None, true) => "end".into(),
                (None, false) => "n/a".into(),
            };
            vec![
                p.probe.clone(),
                fixed(p.speed_rpm, 0),
                fixed(p.scaled_amplitude_um_pkpk, 2),
                af,
                format!("{:?}", p.position).to_lowercase(),
                p.required_margin_pct.map_or("none".into(), |m| fixed(m, 1)),
                fixed(p.actual_margin_pct, 1),
                verdict(p.pass),
            ]
        })
        .collect();
    out.push_str(&render(
        &[
            "probe",
            "peak rpm",
            "scaled µm pk-pk",
            "AF",
            "position",
            "req SM %",
            "act SM %",
            "SM",
        ],
        &rows,
    ));
    out.push('\n');
    let rows: Vec<Vec<String>> = r
        .probes
        .iter()
        .map(|p| {
            vec![
                p.probe.clone(),
                fixed(p.max_scaled_um_pkpk, 2),
                fixed(p.at_speed_rpm, 0),
                fixed(p.limit_um_pkpk, 2),
                verdict(p.pass),
            ]
        })
        .collect();
    out.push_str(&render(
        &[
            "probe",
            "max scaled µm pk-pk (operating range)",
            "at rpm",
            "A_vl µm pk-pk",
            "limit",
        ],
        &rows,
    ));
    if !r.clearances.is_empty() {
        out.push('\n');
        let rows: Vec<Vec<String>> = r
            .clearances
            .iter()
            .map(|c| {
                vec![
                    c.location.clone(),
                    fixed(c.max_scaled_um_pkpk, 2),
                    fixed(c.at_speed_rpm, 0),
                    fixed(c.diametral_clearance_um, 1),
                    fixed(c.allowed_um_pkpk, 1),
                    verdict(c.pass),
                ]
            })
            .collect();
        out.push_str(&render(
            &[
                "location",
                "max scaled µm pk-pk",
                "at rpm",
                "clearance µm",
                "75 % µm",
                "clearance",
            ],
            &rows,
        ));
    }
    out.push_str(&format!("\nAPI 684 overall: {}\n", verdict(r.pass)));
    out
}

/// The unbalance response as pretty JSON, with the API 684 report under `api684` when given.
pub fn unbalance_json(
    r: &UnbalanceResult,
    report: Option<&Api684Report>,
) -> serde_json::Result<String> {
    let mut v = serde_json::to_value(r)?;
    if let (Some(rep), Some(obj)) = (report, v.as_object_mut()) {
        obj.insert("api684".into(), serde_json::to_value(rep)?);
    }
    serde_json::to_string_pretty(&v)
}
