//! Every way a model file can be wrong gives an error (never a panic) that names the file, the
//! element, the field and the value. Each case starts from a model that parses and changes one
//! thing, so the error is known to come from that change.

use rotordyn::model::Model;

/// A native model that uses every feature: two materials (G and nu), a conical hollow section,
/// disks from mass and from geometry, a point mass, a pedestal, a speed table and a seal.
const NATIVE: &str = r#"
name = "validation base"

[materials.steel]
E = 211e9
G = 81.2e9
rho = 7810.0

[materials.alu]
E = 70e9
nu = 0.33
rho = 2700.0

[[shaft]]
length = 0.5
od = 0.05
material = "steel"
elements = 2

[[shaft]]
length = 0.4
od = 0.06
id = 0.02
od_right = 0.04
id_right = 0.01
material = "alu"
elements = 2
tag = "cone"

[[disk]]
node = 2
mass = 10.0
Id = 0.05
Ip = 0.1
tag = "d1"

[[disk]]
node = 3
width = 0.05
od = 0.2
bore = 0.05
material = "steel"
tag = "d2"

[[point_mass]]
node = 1
mass = 2.0

[[pedestal]]
name = "ped"
mass = 20.0
kxx = 1e8
cxx = 100.0

[[bearing]]
node = 0
kxx = 1e7
cxx = 1e3
tag = "left"

[[bearing]]
node = 4
link = "ped"
speeds_rpm = [0.0, 3000.0, 6000.0]
kxx = [1e7, 2e7, 3e7]
kxy = [0.0, 1e6, 2e6]
cxx = 500.0
tag = "right"

[[seal]]
node = 3
kxx = 1e5
kxy = 1e4
kyx = -1e4
"#;

const FRISWELL: &str = include_str!("../../../examples/friswell_5_9_1.toml");
const ROSS: &str = include_str!("../../../tests/data/ross/features.toml");

/// Parses `good` (must succeed), replaces the single occurrence of `from` by `to`, parses again
/// and returns the error message, which must contain every one of `needles`.
#[track_caller]
fn bad(good: &str, from: &str, to: &str, needles: &[&str]) -> String {
    if let Err(e) = Model::from_toml_str(good, "good.toml") {
        panic!("the good version does not parse: {e}");
    }
    assert_eq!(
        good.matches(from).count(),
        1,
        "test setup: {from:?} must occur exactly once"
    );
    let text = good.replacen(from, to, 1);
    let msg = match Model::from_toml_str(&text, "bad.toml") {
        Ok(_) => panic!("replacing {from:?} by {to:?} was accepted"),
        Err(e) => e.to_string(),
    };
    eprintln!("{from:?} -> {to:?}:\n    {msg}");
    assert!(msg.contains("bad.toml"), "{msg:?} does not name the file");
    for n in needles {
        assert!(msg.contains(n), "{msg:?} does not contain {n:?}");
    }
    msg
}

// ---------------------------------------------------------------- native: shaft sections

#[test]
fn good_models_parse() {
    let m = Model::from_toml_str(NATIVE, "good.toml").unwrap();
    assert_eq!(m.shaft.len(), 4);
    assert_eq!(m.disks.len(), 2);
    assert_eq!(m.point_masses.len(), 2);
    assert_eq!(m.bearings.len(), 4);
    assert_eq!(m.support_nodes(), vec![5]);
    Model::from_toml_str(FRISWELL, "good.toml").unwrap();
    Model::from_toml_str(ROSS, "good.toml").unwrap();
}

#[test]
fn section_length() {
    bad(
        NATIVE,
        "length = 0.5",
        "length = 0.0",
        &["shaft section 0", "length = 0"],
    );
    bad(
        NATIVE,
        "length = 0.5",
        "length = -0.5",
        &["shaft section 0", "length = -0.5"],
    );
    bad(
        FRISWELL,
        "length = 1.5",
        "length = -1.5",
        &["shaft section 0", "length = -1.5"],
    );
}

#[test]
fn section_outer_diameter() {
    bad(
        NATIVE,
        "od = 0.05\nmaterial",
        "od = 0.0\nmaterial",
        &["shaft section 0", "od = 0"],
    );
    bad(
        NATIVE,
        "od = 0.05\nmaterial",
        "od = -0.05\nmaterial",
        &["shaft section 0", "od = -0.05"],
    );
    bad(
        NATIVE,
        "od_right = 0.04",
        "od_right = 0.0",
        &["shaft section 1", "od_right = 0"],
    );
    bad(
        NATIVE,
        "od_right = 0.04",
        "od_right = -0.04",
        &["shaft section 1", "od_right = -0.04"],
    );
}

#[test]
fn section_inner_diameter() {
    // Solid section given a bore equal to, then larger than, its outer diameter.
    bad(
        NATIVE,
        "od = 0.05\nmaterial",
        "od = 0.05\nid = 0.05\nmaterial",
        &["shaft section 0", "id = 0.05", "0.05"],
    );
    bad(
        NATIVE,
        "od = 0.05\nmaterial",
        "od = 0.05\nid = 0.07\nmaterial",
        &["shaft section 0", "id = 0.07"],
    );
    bad(
        NATIVE,
        "id = 0.02",
        "id = -0.02",
        &["shaft section 1", "id = -0.02"],
    );
    // Conical section: right end.
    bad(
        NATIVE,
        "id_right = 0.01",
        "id_right = 0.04",
        &["shaft section 1", "id_right = 0.04"],
    );
    bad(
        NATIVE,
        "id_right = 0.01",
        "id_right = -0.01",
        &["shaft section 1", "id_right = -0.01"],
    );
    // Only od_right given, below the (constant) bore.
    bad(
        NATIVE,
        "od_right = 0.04\nid_right = 0.01",
        "od_right = 0.015",
        &["shaft section 1", "od_right = 0.015", "0.02"],
    );
}

#[test]
fn section_elements_and_material() {
    bad(
        NATIVE,
        "elements = 2\n\n[[shaft]]",
        "elements = 0\n\n[[shaft]]",
        &["shaft section 0", "elements = 0"],
    );
    bad(
        NATIVE,
        "elements = 2\ntag",
        "elements = -3\ntag",
        &["shaft section 1", "elements = -3"],
    );
    bad(
        NATIVE,
        "material = \"alu\"\n",
        "material = \"bronze\"\n",
        &["shaft section 1", "material = 'bronze'", "alu, steel"],
    );
    // A missing required key is a parse error that names the key and the line.
    bad(
        NATIVE,
        "material = \"alu\"\n",
        "",
        &["missing field `material`", "line"],
    );
}

// ---------------------------------------------------------------- native: materials

#[test]
fn material_values() {
    for (from, to, needle) in [
        ("E = 211e9", "E = 0.0", "E = 0"),
        ("E = 211e9", "E = -211e9", "E = -2.11e11"),
        ("G = 81.2e9", "G = 0.0", "G = 0"),
        ("G = 81.2e9", "G = -81.2e9", "G = -8.12e10"),
        ("rho = 7810.0", "rho = 0.0", "rho = 0"),
        ("rho = 7810.0", "rho = -7810.0", "rho = -7810"),
        // E/(2G) − 1 = 1.11: not a Poisson's ratio.
        ("G = 81.2e9", "G = 50e9", "G = 50000000000"),
    ] {
        let msg = bad(NATIVE, from, to, &["material 'steel'", needle]);
        assert!(!msg.contains("shaft element"), "{msg}");
    }
    for (to, needle) in [
        ("nu = 0.6", "nu = 0.6"),
        ("nu = -1.5", "nu = -1.5"),
        ("nu = -1.0", "nu = -1"),
    ] {
        let msg = bad(NATIVE, "nu = 0.33", to, &["material 'alu'", needle]);
        assert!(msg.contains("Poisson"), "{msg}");
    }
    bad(
        NATIVE,
        "nu = 0.33",
        "nu = 0.33\nG = 26e9",
        &["material 'alu'", "both given"],
    );
    bad(
        NATIVE,
        "nu = 0.33\n",
        "",
        &["material 'alu'", "G = missing"],
    );
    bad(NATIVE, "rho = 2700.0", "", &["missing field `rho`", "line"]);
}

// ---------------------------------------------------------------- native: unknown keys, syntax

#[test]
fn unknown_keys() {
    for (from, to, key) in [
        (
            "name = \"validation base\"",
            "name = \"x\"\ncolour = 3",
            "colour",
        ),
        (
            "elements = 2\ntag",
            "elements = 2\nlenght = 3\ntag",
            "lenght",
        ),
        ("tag = \"d1\"", "tag = \"d1\"\nIz = 1.0", "Iz"),
        ("cxx = 100.0", "cxx = 100.0\nczz = 1.0", "czz"),
        ("nu = 0.33", "nu = 0.33\nalpha = 1", "alpha"),
    ] {
        let msg = bad(
            NATIVE,
            from,
            to,
            &[&format!("unknown field `{key}`"), "line"],
        );
        assert!(msg.contains("expected"), "{msg} lists no known keys");
    }
}

#[test]
fn invalid_toml() {
    bad(NATIVE, "length = 0.5", "length = = 0.5", &["line 15"]);
    bad(NATIVE, "[[disk]]\nnode = 2", "[[disk]\nnode = 2", &["line"]);
    bad(
        NATIVE,
        "length = 0.5",
        "length = \"long\"",
        &["length", "line 15"],
    );
    bad(
        NATIVE,
        "node = 2\nmass",
        "node = 2.5\nmass",
        &["node", "line"],
    );
}

// ---------------------------------------------------------------- native: disks, point masses

#[test]
fn disks() {
    bad(
        NATIVE,
        "node = 2\nmass",
        "node = 9\nmass",
        &["disk 0", "node = 9", "0..4"],
    );
    bad(
        NATIVE,
        "node = 3\nwidth",
        "node = 5\nwidth",
        &["disk 1", "node = 5"],
    );
    bad(
        NATIVE,
        "node = 2\nmass",
        "node = -1\nmass",
        &["disk 0", "node = -1"],
    );
    bad(NATIVE, "mass = 10.0", "mass = 0.0", &["disk 0", "mass = 0"]);
    bad(
        NATIVE,
        "mass = 10.0",
        "mass = -10.0",
        &["disk 0", "mass = -10"],
    );
    bad(NATIVE, "Id = 0.05", "Id = -0.05", &["disk 0", "Id = -0.05"]);
    bad(NATIVE, "Ip = 0.1", "", &["disk 0", "Ip = missing"]);
    // Both mass and geometry, and neither.
    bad(
        NATIVE,
        "mass = 10.0",
        "mass = 10.0\nwidth = 0.05\nod = 0.2",
        &["disk 0", "inconsistent"],
    );
    bad(NATIVE, "mass = 10.0\n", "", &["disk 0", "inconsistent"]);
    bad(NATIVE, "width = 0.05\n", "", &["disk 1", "inconsistent"]);
    bad(
        NATIVE,
        "width = 0.05",
        "width = 0.0",
        &["disk 1", "width = 0"],
    );
    bad(
        NATIVE,
        "bore = 0.05",
        "bore = 0.2",
        &["disk 1", "bore = 0.2"],
    );
    bad(
        NATIVE,
        "bore = 0.05\nmaterial = \"steel\"\n",
        "bore = 0.05\n",
        &["disk 1", "material = missing"],
    );
    bad(
        NATIVE,
        "bore = 0.05\nmaterial = \"steel\"",
        "bore = 0.05\nmaterial = \"gold\"",
        &["disk 1", "material = 'gold'"],
    );
}

#[test]
fn point_masses() {
    bad(
        NATIVE,
        "node = 1\nmass = 2.0",
        "node = 9\nmass = 2.0",
        &["point mass 0", "= 9", "shaft node"],
    );
    bad(
        NATIVE,
        "node = 1\nmass = 2.0",
        "node = 1\nmass = 0.0",
        &["point mass 0", "mass = 0"],
    );
    bad(
        NATIVE,
        "node = 1\nmass = 2.0",
        "node = 1\nmass = 2.0\nmx = 1.0",
        &["point mass 0", "inconsistent"],
    );
}

// ---------------------------------------------------------------- native: bearings, pedestals

#[test]
fn bearing_nodes_and_links() {
    bad(
        NATIVE,
        "node = 0\nkxx",
        "node = 9\nkxx",
        &["bearing 0 'left'", "node = 9"],
    );
    bad(
        NATIVE,
        "node = 4\nlink",
        "node = 7\nlink",
        &["bearing 1 'right'", "node = 7"],
    );
    bad(
        NATIVE,
        "node = 3\nkxx = 1e5",
        "node = 30\nkxx = 1e5",
        &["seal 0", "node = 30"],
    );
    bad(
        NATIVE,
        "link = \"ped\"",
        "link = \"pad\"",
        &["bearing 1", "link = 'pad'", "pedestal"],
    );
    // A link to a node beyond the shaft that has no point mass.
    bad(
        NATIVE,
        "link = \"ped\"",
        "link = 8",
        &["bearing 1 'right'", "link = 8", "point mass"],
    );
    bad(
        NATIVE,
        "link = \"ped\"",
        "link = 4",
        &["bearing 1 'right'", "link = 4"],
    );
    bad(
        NATIVE,
        "node = 0\nkxx = 1e7\n",
        "node = 0\n",
        &["bearing 0", "kxx = missing"],
    );
    bad(
        NATIVE,
        "name = \"ped\"\nmass = 20.0",
        "name = \"ped\"\nmass = 0.0",
        &["pedestal 0 'ped'", "mass = 0"],
    );
}

#[test]
fn bearing_tables() {
    bad(
        NATIVE,
        "kxx = [1e7, 2e7, 3e7]",
        "kxx = [1e7, 2e7]",
        &["bearing 1 'right'", "kxx = 2 values", "3 speeds"],
    );
    bad(
        NATIVE,
        "kxy = [0.0, 1e6, 2e6]",
        "kxy = [0.0, 1e6, 2e6, 3e6]",
        &["bearing 1 'right'", "kxy = 4 values"],
    );
    // A table without speeds.
    bad(
        NATIVE,
        "kxx = 1e7\ncxx = 1e3",
        "kxx = 1e7\ncxx = [1e3, 2e3]",
        &["bearing 0 'left'", "cxx = 2 values", "0 speeds"],
    );
    bad(
        NATIVE,
        "speeds_rpm = [0.0, 3000.0, 6000.0]",
        "speeds_rpm = [0.0, 6000.0, 3000.0]",
        &["bearing 1", "speeds_rpm", "6000", "increasing"],
    );
    bad(
        NATIVE,
        "speeds_rpm = [0.0, 3000.0, 6000.0]",
        "speeds_rpm = [0.0, 3000.0, 3000.0]",
        &["bearing 1", "speeds_rpm", "increasing"],
    );
    bad(
        NATIVE,
        "speeds_rpm = [0.0, 3000.0, 6000.0]",
        "speeds = [0.0, 300.0, 200.0]",
        &["bearing 1", "speeds", "300", "increasing"],
    );
    bad(
        NATIVE,
        "speeds_rpm = [0.0, 3000.0, 6000.0]",
        "speeds_rpm = [0.0, 3000.0, 6000.0]\nspeeds = [0.0, 300.0, 600.0]",
        &["bearing 1", "speeds, speeds_rpm = both given"],
    );
    bad(
        NATIVE,
        "kxx = 1e5",
        "kxx = nan",
        &["seal 0", "kxx = NaN", "finite"],
    );
}

// ---------------------------------------------------------------- native: other

#[test]
fn empty_and_dofs() {
    let msg = Model::from_toml_str("name = \"x\"\n", "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("bad.toml") && msg.contains("shaft"), "{msg}");
    bad(
        NATIVE,
        "name = \"validation base\"",
        "name = \"x\"\n[dofs]\nlateral = false\ntorsion = false\naxial = false",
        &["dofs", "all false"],
    );
}

#[test]
fn missing_file_names_the_path() {
    let path = std::env::temp_dir().join("rotordyn-no-such-dir/no-such-model.toml");
    let msg = Model::from_file(&path).unwrap_err().to_string();
    assert!(msg.contains(&path.display().to_string()), "{msg}");
    assert!(msg.contains("cannot read"), "{msg}");
}

// ---------------------------------------------------------------- ROSS files

#[test]
fn ross_unknown_key() {
    bad(
        ROSS,
        "L = 0.2\nidl = 0.0\nodl = 0.06",
        "L = 0.2\nidl = 0.0\nodl = 0.06\nlenght = 3",
        &["[ShaftElement_Shaft Element 0]", "lenght", "unknown key"],
    );
    bad(
        ROSS,
        "tag = \"Impeller\"",
        "tag = \"Impeller\"\nIz = 1",
        &["[DiskElement_Impeller]", "Iz", "unknown key"],
    );
    bad(
        ROSS,
        "tag = \"Bearing0\"",
        "tag = \"Bearing0\"\nkzx = 1",
        &["[BearingElement_Bearing0]", "kzx", "unknown key"],
    );
    bad(
        ROSS,
        "G_s = 26315789473.684208",
        "G_s = 26315789473.684208\nnu = 0.3",
        &["Shaft Element 3", "material", "nu", "unknown key"],
    );
}

#[test]
fn ross_unknown_class() {
    bad(
        ROSS,
        "[BearingElement_Bearing0]",
        "[BallBearingElement_x]",
        &["BallBearingElement_x", "unsupported ROSS element class"],
    );
    bad(
        ROSS,
        "ross_version = \"2.3.0\"",
        "ross_version = \"2.3.0\"\nspeed = 3",
        &["speed", "unknown top-level key"],
    );
}

#[test]
fn ross_coefficient_length() {
    bad(
        ROSS,
        "kxx = [ 10000000.0, 15000000.0, 20000000.0,]",
        "kxx = [ 10000000.0, 15000000.0,]",
        &[
            "[BearingElement_Bearing0]",
            "kxx = 2 values",
            "3 frequencies",
        ],
    );
    bad(
        ROSS,
        "frequency = [ 0.0, 500.0, 1000.0,]",
        "frequency = [ 0.0, 1000.0, 500.0,]",
        &["Bearing0", "frequency", "increasing"],
    );
}

#[test]
fn ross_shaft_values() {
    bad(
        ROSS,
        "L = 0.25",
        "L = -0.25",
        &["Shaft Element 2", "L = -0.25"],
    );
    bad(ROSS, "L = 0.25", "L = 0", &["Shaft Element 2", "L = 0"]);
    bad(
        ROSS,
        "idr = 0.02\nodr = 0.05",
        "idr = 0.05\nodr = 0.05",
        &["Shaft Element 2", "idr = 0.05"],
    );
    bad(
        ROSS,
        "idr = 0.02\nodr = 0.05",
        "idr = 0.02\nodr = 0",
        &["Shaft Element 2", "odr = 0"],
    );
    bad(
        ROSS,
        "G_s = 26315789473.684208",
        "G_s = 1e10",
        &[
            "Shaft Element 3",
            "material 'Aluminium'",
            "G = 10000000000",
            "Poisson",
        ],
    );
    bad(
        ROSS,
        "L = 0.25",
        "L = \"long\"",
        &["Shaft Element 2", "L", "must be a number"],
    );
}

#[test]
fn ross_torque_is_refused() {
    // Axial force is supported (stress stiffening, tests/ross_parity.rs); torque is not yet.
    bad(
        ROSS,
        "n = 1\naxial_force = 0\ntorque = 0",
        "n = 1\naxial_force = 0\ntorque = 5.5",
        &["[ShaftElement_Shaft Element 1]", "torque = 5.5"],
    );
}

#[test]
fn ross_node_gap_and_support() {
    // Shaft elements on nodes 0, 1, 2, 3, 5: nothing starts at node 4.
    bad(
        ROSS,
        "n = 4\naxial_force = 0",
        "n = 5\naxial_force = 0",
        &["no element starts at node 4"],
    );
    // Elements on 0, 1, 10¹², 3, 4: gap at node 2, found without a table of 10¹² nodes.
    bad(
        ROSS,
        "odr = 0.05\nn = 2\n",
        "odr = 0.05\nn = 1000000000000\n",
        &["no element starts at node 2"],
    );
    bad(
        ROSS,
        "odr = 0.05\nn = 2\n",
        "odr = 0.05\nn = -2\n",
        &["Shaft Element 2", "n = -2"],
    );
    // The support node 6 (n_link of Bearing1) loses its point mass.
    let start = ROSS.find("[PointMass_SupportMass]").unwrap();
    let end = start + ROSS[start..].find("\n\n").unwrap();
    bad(
        ROSS,
        &ROSS[start..end],
        "",
        &["Bearing1", "link = 6", "point mass"],
    );
    bad(
        ROSS,
        "n = 5\nn_link = 6",
        "n = 5\nn_link = 60",
        &["Bearing1", "60", "point mass"],
    );
    bad(
        ROSS,
        "Id = 0.02",
        "Id = -0.02",
        &["disk", "Impeller", "Id = -0.02"],
    );
    bad(ROSS, "m = 8.0", "m = 0.0", &["disk", "Impeller", "m = 0"]);
    bad(
        ROSS,
        "n = 4\nm = 8.0",
        "n = 40\nm = 8.0",
        &["Impeller", "n = 40"],
    );
}

#[test]
fn ross_invalid_toml() {
    bad(
        ROSS,
        "[DiskElement_Impeller]",
        "[DiskElement_Impeller",
        &["line"],
    );
}
