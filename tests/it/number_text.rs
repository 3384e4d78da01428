//! `output::push_shortest` writes exactly what the standard library's `{}` / `{:e}` would (the
//! text `motion.mot`, `torques.sto` and `evasolve dynamics` have always had), on millions of
//! values: random bit patterns, every decade, integers, halves and the edges of the two forms.

use evasolve::util::io::push_shortest;

/// The layout the files had before: plain decimals in [1e-4, 1e15) and zero, scientific otherwise.
fn reference(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn check(x: f64, buf: &mut zmij::Buffer, out: &mut String) {
    out.clear();
    push_shortest(out, buf, x);
    assert_eq!(*out, reference(x), "bits {:#x}", x.to_bits());
}

struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

#[test]
fn random_bit_patterns_read_as_the_standard_library_writes_them() {
    let (mut buf, mut out) = (zmij::Buffer::new(), String::new());
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    let mut checked = 0;
    while checked < 2_000_000 {
        let x = f64::from_bits(rng.next());
        if x.is_finite() {
            check(x, &mut buf, &mut out);
            checked += 1;
        }
    }
}

#[test]
fn the_numbers_a_result_file_holds_read_as_the_standard_library_writes_them() {
    let (mut buf, mut out) = (zmij::Buffer::new(), String::new());
    let mut rng = XorShift(12345);
    for e in -40..40 {
        let decade = 10f64.powi(e);
        for _ in 0..20_000 {
            let u = (rng.next() >> 11) as f64 / (1u64 << 53) as f64;
            check(u * decade * 10.0, &mut buf, &mut out);
            check(-u * decade, &mut buf, &mut out);
        }
    }
    for i in -100_000..100_000 {
        check(i as f64, &mut buf, &mut out);
        check(i as f64 * 0.5, &mut buf, &mut out);
        check(i as f64 * 1e-3, &mut buf, &mut out);
        check((i as f64).to_radians().to_degrees(), &mut buf, &mut out);
    }
    let edges = [
        0.0,
        -0.0,
        1e-4,
        9.999999999999999e-5,
        1e15,
        999999999999999.9,
        1e16,
        5e-324,
        -5e-324,
        f64::MAX,
        f64::MIN,
        f64::MIN_POSITIVE,
        f64::EPSILON,
        0.1,
        0.2,
        0.30000000000000004,
        1e21,
        1e22,
        1e23,
    ];
    for x in edges {
        check(x, &mut buf, &mut out);
        check(x.next_up(), &mut buf, &mut out);
        check(x.next_down(), &mut buf, &mut out);
    }
}

#[test]
fn exact_ties_are_broken_upwards_as_the_standard_library_breaks_them() {
    let (mut buf, mut out) = (zmij::Buffer::new(), String::new());
    for x in [
        f64::from_bits(0x4230_d3db_2c21_1400), // 72273832993.078125, a tie at the 16th digit
        f64::from_bits(0x4317_9085_685d_83c9), // a tie at the 17th digit
        0.5,
        0.125,
        2.5,
        1e-4 + 0.0,
        4503599627370497.5,
    ] {
        check(x, &mut buf, &mut out);
        check(-x, &mut buf, &mut out);
    }
}

/// The whole `torques.sto` and `motion.mot` of a bundled task, data rows rebuilt here with the
/// standard library's formatting: the files keep their bytes.
#[test]
fn storage_files_of_a_bundled_task_keep_the_standard_library_text() {
    let overrides = evasolve::task::Overrides { rate: Some(20.0) };
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tasks/spartan_circle.yaml");
    let task = evasolve::task::load_with(&path, &overrides).unwrap();
    let sol = evasolve::solve::solve(&task).unwrap();
    let nv = sol.nv;
    let rows = |text: &str, values: &dyn Fn(usize, usize) -> f64| {
        let body: Vec<&str> = text.lines().skip_while(|l| *l != "endheader").skip(2).collect();
        assert_eq!(body.len(), sol.len());
        for (k, line) in body.iter().enumerate() {
            let mut want = reference(sol.time[k]);
            for j in 0..nv {
                want.push('\t');
                want.push_str(&reference(values(k, j)));
            }
            assert_eq!(*line, want, "row {k}");
        }
    };
    let rotational = |j: usize| task.model.dofs[j].kind.is_rotational();
    let motion = evasolve::cli::opensim::motion_mot(&task, &sol);
    rows(&motion, &|k, j| {
        let q = sol.q[k * nv + j];
        if rotational(j) {
            q.to_degrees()
        } else {
            q
        }
    });
    rows(&evasolve::cli::opensim::torques_sto(&task, &sol), &|k, j| {
        sol.tau[k * nv + j]
    });
}
