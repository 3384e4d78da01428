//! Motion CSV text through the steps of `evasolve dynamics` on robots/arm7.urdf.
#![no_main]

use std::path::Path;
use std::sync::OnceLock;

use evasolve::multibody::model::Model;
use libfuzzer_sys::fuzz_target;

fn arm7() -> &'static Model {
    static MODEL: OnceLock<Model> = OnceLock::new();
    MODEL.get_or_init(|| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots/arm7.urdf");
        evasolve::parsers::urdf::load(&path).expect("robots/arm7.urdf loads")
    })
}

fuzz_target!(|data: &[u8]| evasolve_fuzz::motion_csv(data, arm7()));
