//! `output::push_shortest` writes exactly what the standard library's `{}` / `{:e}` would (the
//! text `motion.mot`, `torques.sto` and `evasolve dynamics` have always had), on millions of
//! values: random bit patterns, every decade, integers, halves and the edges of the two forms.

use evasolve::output::push_shortest;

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
