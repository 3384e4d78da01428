//! Suit presets in body files (`suit: emu`): the EMU's 65.2 kg suit assembly spread over the
//! segments by surface area (`sqrt(m L)`), its 66.46 kg PLSS on the trunk mounted in proportion
//! to the trunk, explicit entries replacing the preset's, and bad words refused with a
//! suggestion. The expected numbers are recomputed here from the bare body the same file
//! generates without a suit, not read from evasolve's preset code.

use std::process::Command;

use approx::assert_relative_eq;
use evasolve::human::urdf_out::Robot;

const BODY: &str = "layout: whole-body\nanthropometry: de-leva-male\nheight: 1.80\nmass: 80\n";

fn build(text: &str) -> Robot {
    evasolve::human::parse(text, "test.body.yaml", "test.body.yaml").unwrap()
}

fn mass(r: &Robot, link: &str) -> f64 {
    r.link(link)
        .unwrap_or_else(|| panic!("no link {link}"))
        .inertial
        .map(|i| i.0)
        .unwrap_or(0.0)
}

/// The y coordinate (m) of a joint's origin in its parent link: a segment's length along y.
fn origin_y(r: &Robot, joint: &str) -> f64 {
    r.joints
        .iter()
        .find(|j| j.name == joint)
        .unwrap_or_else(|| panic!("no joint {joint}"))
        .xyz[1]
}

#[test]
fn emu_preset_adds_the_suit_assembly_and_the_plss() {
    let bare = build(BODY);
    let suited = build(&format!("{BODY}suit: emu\n"));
    assert_relative_eq!(
        suited.total_mass() - bare.total_mass(),
        65.2 + 66.46,
        max_relative = 1e-12
    );
    assert_relative_eq!(mass(&suited, "plss"), 66.46, max_relative = 1e-12);
    // `suit: none` is the bare body.
    let none = build(&format!("{BODY}suit: none\n"));
    assert_eq!(none.total_mass(), bare.total_mass());
    // Sagittal: the planar limbs carry both sides, and so does their suit.
    let sag = BODY.replace("whole-body", "sagittal");
    let bare_s = build(&sag);
    let suited_s = build(&format!("{sag}suit: emu\n"));
    assert_relative_eq!(
        suited_s.total_mass() - bare_s.total_mass(),
        65.2 + 66.46,
        max_relative = 1e-12
    );
}

#[test]
fn emu_shares_follow_surface_area() {
    let bare = build(BODY);
    let suited = build(&format!("{BODY}suit: emu\n"));
    // Share of a segment = sqrt(m L); compare the upper arm against the thigh and the trunk.
    let m = |l: &str| mass(&bare, l);
    let add = |l: &str| mass(&suited, l) - mass(&bare, l);
    let l_arm = -origin_y(&bare, "left_elbow");
    let l_thigh = -origin_y(&bare, "left_knee");
    let l_trunk = origin_y(&bare, "neck");
    let w_arm = (m("left_upper_arm") * l_arm).sqrt();
    let w_thigh = (m("left_upper_leg") * l_thigh).sqrt();
    let w_trunk = (m("trunk") * l_trunk).sqrt();
    assert_relative_eq!(
        add("left_upper_arm") / add("left_upper_leg"),
        w_arm / w_thigh,
        max_relative = 1e-9
    );
    assert_relative_eq!(
        add("trunk") / add("left_upper_leg"),
        w_trunk / w_thigh,
        max_relative = 1e-9
    );
    // Left and right are the same.
    assert_relative_eq!(add("left_upper_arm"), add("right_upper_arm"), max_relative = 1e-12);
    // The shell about the upper arm's long axis (y): share r^2 at the equal-volume radius.
    let r2 = m("left_upper_arm") / (1050.0 * std::f64::consts::PI * l_arm);
    let iyy = |r: &Robot| r.link("left_upper_arm").unwrap().inertial.unwrap().2[(1, 1)];
    // Both centres of mass lie on the axis, so the long-axis moments simply add.
    assert_relative_eq!(
        iyy(&suited) - iyy(&bare),
        add("left_upper_arm") * r2,
        max_relative = 1e-9
    );
}

#[test]
fn explicit_entries_replace_the_presets() {
    let bare = build(BODY);
    let preset = build(&format!("{BODY}suit: emu\n"));
    let mixed = build(&format!(
        "{BODY}suit:\n  preset: emu\n  segments:\n    upper_arm: {{ mass: 1.0, com: 0.5, gyration: [0.3, 0.1, 0.3] }}\n  \
         plss: {{ mass: 50, box: [0.2, 0.8, 0.5], offset: [-0.25, 0.4, 0] }}\n"
    ));
    let add = |r: &Robot, l: &str| mass(r, l) - mass(&bare, l);
    assert_relative_eq!(add(&mixed, "left_upper_arm"), 1.0, max_relative = 1e-12);
    assert_relative_eq!(add(&mixed, "right_upper_arm"), 1.0, max_relative = 1e-12);
    // The segments not named keep the preset's share; the PLSS is the file's.
    assert_relative_eq!(
        add(&mixed, "left_upper_leg"),
        add(&preset, "left_upper_leg"),
        max_relative = 1e-12
    );
    assert_relative_eq!(mass(&mixed, "plss"), 50.0, max_relative = 1e-12);
}

#[test]
fn the_plss_mount_scales_with_the_trunk() {
    for h in [1.55, 1.80, 1.95] {
        let text = BODY.replace("height: 1.80", &format!("height: {h}"));
        let r = build(&format!("{text}suit: emu\n"));
        let trunk = origin_y(&r, "neck");
        let s = trunk / 0.6275;
        let j = r.joints.iter().find(|j| j.name == "plss_mount").unwrap();
        assert_relative_eq!(j.xyz[1], 0.40 * s, max_relative = 1e-9);
        assert_relative_eq!(j.xyz[0], -(0.15 * s + 0.083), max_relative = 1e-9);
    }
}

#[test]
fn a_misspelt_preset_is_refused_with_a_suggestion() {
    for (text, want) in [
        (format!("{BODY}suit: emv\n"), "'suit'"),
        (format!("{BODY}suit: {{ preset: emu2 }}\n"), "'suit.preset'"),
    ] {
        let (code, err) = crate::body_model::model_cli(&text, "b.body.yaml");
        assert_eq!(code, 2, "{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        for w in ["b.body.yaml", want, "unknown suit preset", "did you mean 'emu'"] {
            assert!(err.contains(w), "missing {w:?} in {err}");
        }
    }
}

#[test]
fn inspect_prints_the_mass_budget_or_says_it_is_not_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let body = dir.path().join("b.body.yaml");
    std::fs::write(
        &body,
        format!("{BODY}suit: emu\npayload: {{ mass: 300 kg, box: [1, 0.8, 0.6] }}\n"),
    )
    .unwrap();
    let urdf = dir.path().join("b.urdf");
    let run = |args: &[&std::ffi::OsStr]| {
        let o = Command::new(env!("CARGO_BIN_EXE_evasolve"))
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    run(&["model".as_ref(), body.as_os_str(), "-o".as_ref(), urdf.as_os_str()]);
    // The body alone, from the same file without suit and payload.
    let bare = build(BODY).total_mass();
    let json: serde_json::Value =
        serde_json::from_str(&run(&["inspect".as_ref(), "--json".as_ref(), urdf.as_os_str()])).unwrap();
    let b = &json["mass_budget"];
    assert_relative_eq!(b["body"].as_f64().unwrap(), bare, max_relative = 1e-9);
    assert_relative_eq!(b["suit"].as_f64().unwrap(), 65.2, max_relative = 1e-9);
    assert_relative_eq!(b["plss"].as_f64().unwrap(), 66.46, max_relative = 1e-9);
    assert_relative_eq!(b["payload"].as_f64().unwrap(), 300.0, max_relative = 1e-9);
    assert_relative_eq!(
        json["total_mass"].as_f64().unwrap(),
        bare + 65.2 + 66.46 + 300.0,
        max_relative = 1e-9
    );
    let text = run(&["inspect".as_ref(), urdf.as_os_str()]);
    assert!(
        text.contains("mass budget (recorded by `evasolve model`): body ")
            && text.contains("suit 65.2000 kg, PLSS 66.4600 kg, payload 300.0000 kg"),
        "{text}"
    );
    // An edited URDF: the budget no longer adds up, and inspect says so.
    let edited = std::fs::read_to_string(&urdf)
        .unwrap()
        .replacen("<mass value=\"300\"/>", "<mass value=\"310\"/>", 1);
    assert!(
        edited.contains("<mass value=\"310\"/>"),
        "the payload link's mass line moved"
    );
    std::fs::write(&urdf, edited).unwrap();
    let text = run(&["inspect".as_ref(), urdf.as_os_str()]);
    assert!(text.contains("the URDF was edited after it was generated"), "{text}");
    // A hand-written URDF does not say.
    let arm = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/arm7.urdf");
    let text = run(&["inspect".as_ref(), arm.as_os_str()]);
    assert!(text.contains("mass budget: not recorded"), "{text}");
    let json: serde_json::Value =
        serde_json::from_str(&run(&["inspect".as_ref(), "--json".as_ref(), arm.as_os_str()])).unwrap();
    assert!(json["mass_budget"].is_null());
}
