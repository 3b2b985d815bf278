//! Accuracy of every conversion against mpmath references (tests/fixtures/rotations.jsonl,
//! written by tests/fixtures/generate_rotations.py; its README defines every field).
//!
//! Each record is one exact f64 input in one representation with double-double references
//! for every output. The test converts the input to every representation through
//! [`Representation::convert`] (the path the CLI and the Python bindings use) and measures:
//! - quaternion, matrix, 6D, rotation vector, MRP, axis: max component error in ulps of the
//!   largest reference component (quaternions sign-invariantly);
//! - Euler angles, in all 24 sequences, by the rotation they encode: the geodesic angle in
//!   radians between `from_euler(seq, output)` and the reference (the individual outer angles
//!   are ill-conditioned near gimbal lock, the rotation is not).
//!
//! It prints the maximum per conversion and class beside SciPy 1.17.1's on the same inputs
//! (`cargo test -p posekit --test accuracy -- --nocapture`) and asserts the bounds of the
//! foundations issue.

use posekit::batch::{self, Kernel};
use posekit::{EulerSeq, Quat, Representation, Rot3};
use serde::Deserialize;
use std::collections::BTreeMap;

const FIXTURES: &str = include_str!("fixtures/rotations.jsonl");

/// A double-double reference value: `hi + lo`.
type Ref = [f64; 2];

#[derive(Deserialize)]
struct Record {
    class: String,
    input: String,
    seq: String,
    #[serde(rename = "in")]
    values: Vec<f64>,
    #[serde(rename = "ref")]
    reference: References,
    scipy: Option<Scipy>,
}

#[derive(Deserialize)]
struct References {
    quat: Vec<Ref>,
    matrix: Vec<Ref>,
    rotvec: Vec<Ref>,
    axis: Vec<Ref>,
    angle: Ref,
    mrp: Vec<Ref>,
    sixd: Vec<Ref>,
}

#[derive(Deserialize)]
struct Scipy {
    quat: Option<Vec<f64>>,
    matrix: Option<Vec<f64>>,
    rotvec: Option<Vec<f64>>,
    mrp: Option<Vec<f64>>,
    euler: Option<Vec<f64>>,
}

/// The spacing of f64 at |x| (the ulp); the smallest subnormal at 0.
fn ulp(x: f64) -> f64 {
    let a = x.abs();
    f64::from_bits(a.to_bits() + 1) - a
}

/// max_i |out_i − ref_i| in ulps of max(max_i |ref_i|, floor).
///
/// `floor` is the magnitude below which only absolute accuracy is attainable (see
/// `absolute_floor`).
fn ulp_error(out: &[f64], reference: &[Ref], floor: f64) -> f64 {
    assert_eq!(out.len(), reference.len());
    let scale = reference.iter().fold(floor, |m, r| m.max(r[0].abs()));
    let worst = out
        .iter()
        .zip(reference)
        .fold(0.0_f64, |m, (o, r)| m.max(((o - r[0]) - r[1]).abs()));
    if worst == 0.0 {
        0.0
    } else {
        worst / ulp(scale)
    }
}

/// Quaternion error, invariant to the sign of the output.
fn quat_error(out: &[f64], reference: &[Ref]) -> f64 {
    let neg: Vec<f64> = out.iter().map(|v| -v).collect();
    ulp_error(out, reference, 0.0).min(ulp_error(&neg, reference, 0.0))
}

fn reference_quat(r: &References) -> Quat {
    Quat::from_xyzw_unchecked(r.quat[0][0], r.quat[1][0], r.quat[2][0], r.quat[3][0])
}

/// The rotation error in radians of Euler angles `angles` in `seq` against the reference.
fn euler_error(seq: EulerSeq, angles: [f64; 3], reference: Quat) -> f64 {
    let q = Quat::from_euler(seq, angles).expect("finite Euler angles");
    reference.angle_to(q)
}

/// Where an output is much smaller than the numbers it is computed from, an f64
/// implementation can be accurate only to ~ε of those numbers: a rotation vector of norm
/// above π wraps, Euler angles cancel. The input's own magnitude is then the scale of the
/// attainable (absolute) accuracy of 3-parameter outputs.
fn absolute_floor(rec: &Record) -> f64 {
    match rec.input.as_str() {
        "rotvec" | "euler" => rec.values.iter().fold(0.0_f64, |m, v| m.max(v.abs())),
        "axis_angle" => rec.values[3].abs(),
        _ => 0.0,
    }
}

fn input_representation(rec: &Record) -> Representation {
    match rec.input.as_str() {
        "quat" => Representation::Quat,
        "matrix" => Representation::Matrix,
        "rotvec" => Representation::RotVec,
        "axis_angle" => Representation::AxisAngle,
        "mrp" => Representation::Mrp,
        "sixd" => Representation::SixD,
        "euler" => Representation::Euler(EulerSeq::new(&rec.seq).expect("fixture sequence")),
        other => panic!("unknown input kind {other} in the fixtures"),
    }
}

/// Maximum errors, ours and SciPy's, per (conversion, class).
#[derive(Default)]
struct Table {
    rows: BTreeMap<(String, String), (f64, Option<f64>, usize)>,
}

impl Table {
    fn add(&mut self, conv: String, class: &str, ours: f64, scipy: Option<f64>) {
        let e = self
            .rows
            .entry((conv, class.to_string()))
            .or_insert((0.0, None, 0));
        e.0 = e.0.max(ours);
        if let Some(s) = scipy {
            e.1 = Some(e.1.map_or(s, |m: f64| m.max(s)));
        }
        e.2 += 1;
    }

    fn print(&self) {
        println!("\n| conversion | class | cases | posekit max | SciPy 1.17.1 max |");
        println!("|---|---|---:|---:|---:|");
        for ((conv, class), (ours, scipy, n)) in &self.rows {
            let unit = if conv.ends_with("euler") {
                " rad"
            } else {
                " ulp"
            };
            let fmt = |v: f64| {
                if unit == " rad" {
                    format!("{v:.2e}{unit}")
                } else {
                    format!("{v:.2}{unit}")
                }
            };
            let s = scipy.map_or("–".to_string(), fmt);
            println!("| {conv} | {class} | {n} | {} | {s} |", fmt(*ours));
        }
    }

    /// The largest error of ours over rows whose output is `output` and class matches.
    fn max_where(&self, output: &str, class: impl Fn(&str) -> bool) -> f64 {
        self.rows
            .iter()
            .filter(|((conv, cl), _)| conv.ends_with(&format!("→{output}")) && class(cl))
            .fold(0.0, |m, (_, v)| m.max(v.0))
    }
}

fn measure(rec: &Record, table: &mut Table) {
    let from = input_representation(rec);
    let q = from
        .decode(&rec.values, false)
        .unwrap_or_else(|e| panic!("{} {}: {:?} refused: {e}", rec.class, rec.input, rec.values));
    let r = &rec.reference;
    let scipy = rec.scipy.as_ref();
    let floor = absolute_floor(rec);
    let conv = |to: &str| format!("{}→{to}", rec.input);
    let tol = posekit::DEFAULT_ORTHONORMAL_TOLERANCE;
    let enc = |to: Representation| {
        from.convert(to, &rec.values, false, tol)
            .expect("decoded above")
            .values()
            .to_vec()
    };

    let s = scipy
        .and_then(|s| s.quat.as_ref())
        .map(|v| quat_error(v, &r.quat));
    table.add(
        conv("quat"),
        &rec.class,
        quat_error(&enc(Representation::Quat), &r.quat),
        s,
    );

    let s = scipy
        .and_then(|s| s.matrix.as_ref())
        .map(|v| ulp_error(v, &r.matrix, 0.0));
    let ours = ulp_error(&enc(Representation::Matrix), &r.matrix, 0.0);
    table.add(conv("matrix"), &rec.class, ours, s);

    let ours = ulp_error(&enc(Representation::SixD), &r.sixd, 0.0);
    table.add(conv("6d"), &rec.class, ours, None);

    let s = scipy
        .and_then(|s| s.rotvec.as_ref())
        .map(|v| ulp_error(v, &r.rotvec, floor));
    let ours = ulp_error(&enc(Representation::RotVec), &r.rotvec, floor);
    table.add(conv("rotvec"), &rec.class, ours, s);

    let aa = enc(Representation::AxisAngle);
    let angle_err = ulp_error(&aa[3..], &[r.angle], floor);
    // The axis of a rotation much smaller than its inputs (Euler angles that cancel) is
    // ill-conditioned by floor/θ: score it as the rotation vector θ·axis would be.
    let theta = r.angle[0];
    let axis_err = if theta == 0.0 {
        0.0
    } else {
        ulp_error(&aa[..3], &r.axis, 0.0) * (theta / theta.max(floor)).min(1.0)
    };
    table.add(
        conv("axis-angle"),
        &rec.class,
        angle_err.max(axis_err),
        None,
    );

    // SciPy's MRP at exactly π is ±p (both are that rotation); score it sign-invariantly.
    let s = scipy.and_then(|s| s.mrp.as_ref()).map(|v| {
        let neg: Vec<f64> = v.iter().map(|x| -x).collect();
        ulp_error(v, &r.mrp, floor).min(ulp_error(&neg, &r.mrp, floor))
    });
    table.add(
        conv("mrp"),
        &rec.class,
        ulp_error(&enc(Representation::Mrp), &r.mrp, floor),
        s,
    );

    // Euler: every sequence, judged by the rotation; SciPy only has the record's sequence.
    let reference = reference_quat(r);
    let mut worst = 0.0_f64;
    for seq in EulerSeq::ALL {
        let e = q.to_euler(seq);
        check_euler_ranges(seq, e.angles, rec);
        if e.gimbal_lock {
            assert_eq!(e.angles[2], 0.0, "gimbal lock must zero the third angle");
        }
        worst = worst.max(euler_error(seq, e.angles, reference));
    }
    // The batch kernels of the Python bindings, on every instruction set available.
    for kernel in [Kernel::Portable, Kernel::Avx2Fma, Kernel::Avx512] {
        if kernel.is_available() {
            measure_batch(rec, q, kernel, table);
        }
    }

    let seq = EulerSeq::new(&rec.seq).expect("fixture sequence");
    let s = scipy
        .and_then(|s| s.euler.as_ref())
        .map(|a| euler_error(seq, [a[0], a[1], a[2]], reference));
    table.add(conv("euler"), &rec.class, worst, s);

    // The typed matrix path: `Rot3::from_rows` keeps a matrix that is orthonormal to
    // rounding as it is, and projects a noisier one.
    if rec.input == "matrix" {
        let v = &rec.values;
        let rows = [[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]];
        let m = Rot3::from_rows(rows).expect("fixture matrix").to_rows();
        let flat: Vec<f64> = m.iter().flatten().copied().collect();
        table.add(
            "matrix→Rot3".into(),
            &rec.class,
            ulp_error(&flat, &r.matrix, 0.0),
            None,
        );
    }
}

/// The `posekit::batch` conversions of the decoded quaternion `q` (and of the input matrix),
/// scored as the scalar ones; their rows are named `… [batch Kernel]→output`, so the same
/// bounds apply.
fn measure_batch(rec: &Record, q: Quat, kernel: Kernel, table: &mut Table) {
    let r = &rec.reference;
    let floor = absolute_floor(rec);
    let conv = |to: &str| format!("{} [batch {kernel:?}]→{to}", rec.input);
    let qa = q.to_array();
    let reference = reference_quat(r);
    let mut worst = 0.0_f64;
    for seq in EulerSeq::ALL {
        let mut e = [0.0; 3];
        let locked = batch::quat_to_euler(kernel, seq, 1.0, &qa, &mut e);
        assert_eq!(locked, q.to_euler(seq).gimbal_lock, "gimbal flag, {seq}");
        check_euler_ranges(seq, e, rec);
        if locked {
            assert_eq!(e[2], 0.0, "gimbal lock must zero the third angle");
        }
        worst = worst.max(euler_error(seq, e, reference));
    }
    table.add(conv("euler"), &rec.class, worst, None);

    let mut v = [0.0; 3];
    batch::quat_to_rotvec(kernel, 1.0, &qa, &mut v);
    table.add(
        conv("rotvec"),
        &rec.class,
        ulp_error(&v, &r.rotvec, floor),
        None,
    );

    let mut a = [0.0; 1];
    batch::quat_angle(kernel, &qa, &mut a);
    table.add(
        conv("axis-angle"),
        &rec.class,
        ulp_error(&a, &[r.angle], floor),
        None,
    );

    if rec.input == "euler" {
        let seq = EulerSeq::new(&rec.seq).expect("fixture sequence");
        let mut out = [0.0; 4];
        batch::euler_to_quat(kernel, seq, 1.0, &rec.values, &mut out).expect("finite angles");
        table.add(conv("quat"), &rec.class, quat_error(&out, &r.quat), None);
        // In degrees, where degree values exist that the conversion's f64(π/180) product
        // maps onto the fixture's radians exactly (so that the reference is theirs).
        if let Some(d) = degrees_of(&rec.values) {
            batch::euler_to_quat(kernel, seq, DEG, &d, &mut out).expect("finite angles");
            table.add(
                format!("{} [batch {kernel:?}, degrees]→quat", rec.input),
                &rec.class,
                quat_error(&out, &r.quat),
                None,
            );
        }
    }

    if rec.input == "matrix" {
        let mut m = [0.0; 4];
        batch::matrix_to_quat(kernel, true, f64::INFINITY, &rec.values, &mut m)
            .expect("fixture matrix");
        table.add(conv("quat"), &rec.class, quat_error(&m, &r.quat), None);
        if rec.class != "noisy_matrix" {
            batch::matrix_to_quat(kernel, false, f64::INFINITY, &rec.values, &mut m)
                .expect("unchecked");
            table.add(
                format!("matrix [batch {kernel:?}, unchecked]→quat"),
                &rec.class,
                quat_error(&m, &r.quat),
                None,
            );
        }
    }
}

/// f64(π/180), the factor the conversions apply to degrees.
const DEG: f64 = std::f64::consts::PI / 180.0;

/// Degree values `d` with `d · DEG == a` exactly for every radian angle `a`, if there are.
fn degrees_of(rad: &[f64]) -> Option<Vec<f64>> {
    rad.iter()
        .map(|&a| {
            let d0 = a / DEG;
            (-4_i64..=4)
                .map(|k| f64::from_bits((d0.to_bits() as i64 + k) as u64))
                .find(|d| d * DEG == a)
        })
        .collect()
}

fn check_euler_ranges(seq: EulerSeq, a: [f64; 3], rec: &Record) {
    let pi = std::f64::consts::PI;
    let ctx = || {
        format!(
            "{seq} of {} {} {:?}: {a:?}",
            rec.class, rec.input, rec.values
        )
    };
    assert!(
        a[0] > -pi && a[0] <= pi,
        "first angle out of (−π, π]: {}",
        ctx()
    );
    assert!(
        a[2] > -pi && a[2] <= pi,
        "third angle out of (−π, π]: {}",
        ctx()
    );
    if seq.is_proper() {
        assert!(
            (0.0..=pi).contains(&a[1]),
            "middle angle out of [0, π]: {}",
            ctx()
        );
    } else {
        let h = std::f64::consts::FRAC_PI_2;
        assert!(
            (-h..=h).contains(&a[1]),
            "middle angle out of [−π/2, π/2]: {}",
            ctx()
        );
    }
}

#[test]
fn every_conversion_matches_mpmath_to_a_few_ulp() {
    let mut table = Table::default();
    let mut n = 0;
    for line in FIXTURES.lines().filter(|l| !l.trim().is_empty()) {
        let rec: Record = serde_json::from_str(line).expect("fixture line parses");
        measure(&rec, &mut table);
        n += 1;
    }
    assert!(n > 1000, "fixtures are missing: only {n} records");
    table.print();

    // (output, the noisy-matrix class or the exact classes, bound): ulps, Euler in radians.
    let bounds = [
        ("quat", false, 2.0),
        ("matrix", false, 2.0),
        ("6d", false, 2.0),
        ("quat", true, 20.0),
        ("matrix", true, 20.0),
        ("rotvec", false, 2.0),
        ("mrp", false, 2.0),
        ("axis-angle", false, 2.0),
        ("euler", false, 2e-15),
        ("euler", true, 2e-15),
        ("Rot3", false, 2.0),
        ("Rot3", true, 20.0),
    ];
    let mut failures = Vec::new();
    for (output, noisy, bound) in bounds {
        let worst = table.max_where(output, |class| (class == "noisy_matrix") == noisy);
        if worst > bound {
            failures.push(format!("{output}: max error {worst:e} exceeds {bound:e}"));
        }
    }
    assert!(
        failures.is_empty(),
        "accuracy bounds violated:\n{}",
        failures.join("\n")
    );
}

/// Euler angles → quaternion at large angles (to 1.7e308) and in degrees
/// (tests/fixtures/euler_batch.jsonl, mpmath): the scalar conversion (angles times the unit
/// first, as the Python bindings do) and the batch kernels, ≤ 2 ulp of the largest component.
#[test]
fn euler_to_quat_matches_mpmath_at_large_angles_and_in_degrees() {
    #[derive(Deserialize)]
    struct Case {
        seq: String,
        unit: String,
        #[serde(rename = "in")]
        values: [f64; 3],
        #[serde(rename = "ref")]
        reference: Vec<Ref>,
    }
    let mut worst: BTreeMap<String, f64> = BTreeMap::new();
    let mut n = 0;
    for line in include_str!("fixtures/euler_batch.jsonl").lines() {
        if line.trim().is_empty() {
            continue;
        }
        let c: Case = serde_json::from_str(line).expect("fixture line parses");
        let seq = EulerSeq::new(&c.seq).expect("fixture sequence");
        let unit = if c.unit == "deg" { DEG } else { 1.0 };
        let mut add = |name: String, q: &[f64]| {
            let e = quat_error(q, &c.reference);
            let w = worst.entry(name).or_insert(0.0);
            *w = w.max(e);
        };
        let q = Quat::from_euler(seq, c.values.map(|a| a * unit)).expect("finite");
        add(format!("scalar, {}", c.unit), &q.to_array());
        for kernel in [Kernel::Portable, Kernel::Avx2Fma, Kernel::Avx512] {
            if kernel.is_available() {
                let mut out = [0.0; 4];
                batch::euler_to_quat(kernel, seq, unit, &c.values, &mut out).expect("finite");
                add(format!("batch {kernel:?}, {}", c.unit), &out);
            }
        }
        n += 1;
    }
    assert!(n >= 1000, "fixtures are missing: only {n} records");
    println!("\n| Euler → quat (large angles, degrees) | max ulp |\n|---|---:|");
    for (name, w) in &worst {
        println!("| {name} | {w:.2} |");
    }
    for (name, w) in &worst {
        assert!(*w <= 2.0, "{name}: {w} ulp exceeds 2");
    }
}
