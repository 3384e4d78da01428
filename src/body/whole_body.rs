//! Placeholder replaced below.
use super::segment::Ctx;
use super::spec::BodyFile;
use super::urdf_out::Robot;
use crate::error::Result;
pub fn build(ctx: &Ctx, _raw: &BodyFile) -> Result<Robot> {
    Err(ctx.bad("layout", "whole-body: not yet"))
}
