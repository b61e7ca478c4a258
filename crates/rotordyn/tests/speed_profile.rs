//! Piecewise speed profiles (issue 15): a profile of one ramp is the linear run-up; speed,
//! angular acceleration and angle are continuous across segments and the angle is the
//! closed-form integral of the speed; bad segments are refused.

use rotordyn::integrate::{Piecewise, Segment, SpeedProfile};

fn seg(from: f64, to: f64, duration: f64) -> Segment {
    Segment { from, to, duration }
}

#[test]
fn one_ramp_is_the_linear_run_up_bit_for_bit() {
    let lin = SpeedProfile::Linear {
        from: 31.4,
        to: 157.0,
        duration: 2.5,
    };
    let pw = SpeedProfile::Piecewise(Piecewise::new(&[seg(31.4, 157.0, 2.5)]).unwrap());
    for k in 0..=700 {
        let t = k as f64 * 0.005 - 0.25;
        assert_eq!(
            lin.speed(t).to_bits(),
            pw.speed(t).to_bits(),
            "speed at {t}"
        );
        assert_eq!(
            lin.accel(t).to_bits(),
            pw.accel(t).to_bits(),
            "accel at {t}"
        );
        if t >= 0.0 {
            assert_eq!(
                lin.angle(t).to_bits(),
                pw.angle(t).to_bits(),
                "angle at {t}"
            );
        }
    }
    assert_eq!(lin.max_speed(3.0), pw.max_speed(3.0));
    assert_eq!(lin.max_accel(), pw.max_accel());
}

/// Run up 0 → 300 rad/s in 10 s, hold 5 s, coast down to 100 rad/s in 8 s.
fn up_hold_down() -> SpeedProfile {
    SpeedProfile::Piecewise(
        Piecewise::new(&[
            seg(0.0, 300.0, 10.0),
            seg(300.0, 300.0, 5.0),
            seg(300.0, 100.0, 8.0),
        ])
        .unwrap(),
    )
}

/// η(t) of `up_hold_down` written out by hand, segment by segment.
fn closed_form_angle(t: f64) -> f64 {
    if t <= 10.0 {
        15.0 * t * t // ½ · 30 rad/s² · t²
    } else if t <= 15.0 {
        1500.0 + 300.0 * (t - 10.0)
    } else if t <= 23.0 {
        let s = t - 15.0;
        3000.0 + 300.0 * s - 12.5 * s * s // Ω̇ = −25 rad/s²
    } else {
        3000.0 + 2400.0 - 800.0 + 100.0 * (t - 23.0)
    }
}

#[test]
fn speed_and_angle_are_continuous_and_the_angle_is_the_integral_of_the_speed() {
    let p = up_hold_down();
    for t in [0.0, 3.0, 10.0, 12.5, 15.0, 19.0, 23.0, 30.0] {
        let (a, b) = (p.angle(t), closed_form_angle(t));
        // Both are a handful of roundings of numbers ≤ 6e3: 1e-11 relative.
        assert!(
            (a - b).abs() <= 1e-11 * b.max(1.0),
            "angle at {t}: {a} vs {b}"
        );
    }
    // Continuity at each joint: the values just before and at the joint agree to the
    // first-order change over 1e-9 s.
    let eps = 1e-9;
    for tj in [10.0, 15.0, 23.0] {
        let (w0, w1) = (p.speed(tj - eps), p.speed(tj));
        assert!(
            (w0 - w1).abs() <= 30.0 * eps + 1e-12,
            "speed jumps at {tj}: {w0} {w1}"
        );
        let (a0, a1) = (p.angle(tj - eps), p.angle(tj));
        assert!((a1 - a0 - w1 * eps).abs() <= 1e-9, "angle kinks at {tj}");
    }
    // Ω̇: 30 on the run-up, 0 while holding, −25 coasting down, 0 after.
    for (t, want) in [(5.0, 30.0), (12.0, 0.0), (20.0, -25.0), (25.0, 0.0)] {
        assert_eq!(p.accel(t), want, "Ω̇ at {t}");
    }
    // Trapezoid rule on the piecewise-linear Ω is exact with the joints on the grid.
    let n = 30_000; // h = 1 ms over 30 s
    let h = 30.0 / n as f64;
    let int: f64 = (0..n)
        .map(|i| 0.5 * h * (p.speed(i as f64 * h) + p.speed((i + 1) as f64 * h)))
        .sum();
    assert!(
        (int - p.angle(30.0)).abs() < 1e-8,
        "{int} vs {}",
        p.angle(30.0)
    );
    assert_eq!(p.max_speed(30.0), 300.0);
    assert_eq!(p.max_speed(5.0), 150.0);
    assert!(p.varies() && p.constant_speed().is_none());
}

#[test]
fn bad_segments_are_refused() {
    for (segs, what) in [
        (vec![], "segments"),
        (vec![seg(0.0, 100.0, 0.0)], "duration"),
        (vec![seg(0.0, f64::NAN, 1.0)], "finite"),
        (
            vec![seg(0.0, 100.0, 1.0), seg(120.0, 50.0, 1.0)],
            "continuous",
        ),
        (vec![seg(-1.0, 100.0, 1.0)], "≥ 0"),
    ] {
        let e = Piecewise::new(&segs).unwrap_err().to_string();
        assert!(e.contains(what), "{segs:?}: {e}");
    }
}
