//! The sampling-based rows of Table I, built for the pipeline with their default settings.

use pomnetf_baselines::{Jist, JistConfig, RrtConnect, RrtConnectConfig};
use pomnetf_plan::Planner;

use crate::profile::Method;

/// The planner of a sampling-based method (RRT-Connect, JIST), seeded; an error for a field
/// method, which needs a trained field.
pub fn planner(method: Method, seed: u64) -> anyhow::Result<Box<dyn Planner>> {
    Ok(match method {
        Method::RrtConnect => {
            Box::new(RrtConnect::new(RrtConnectConfig { seed, ..RrtConnectConfig::default() })?)
        }
        Method::Jist => Box::new(Jist::new(JistConfig { seed, ..JistConfig::default() })?),
        Method::PomNetf | Method::PNtfields | Method::Ntfields => {
            anyhow::bail!("{} is a field method: it plans with a trained field", method.name())
        }
    })
}
