//! The one list of methods: the rows of Table I, and the single-grasp JIST that `pomnetf plan`
//! offers beside them. Profiles, records, `pomnetf-bench --methods`, `pomnetf plan --planner`
//! and `--method` all name methods by [`Method::name`]; [`crate::planners::planner`] builds
//! each one's planner.

use pomnetf_field::train::Variant;
use serde::{Deserialize, Serialize};

/// A method: a row of Table I, or [`Method::JistArm`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// POM-NeTF (ours): Eq. 12 plus the Dirichlet energy.
    PomNetf,
    /// P-NTFields: the viscosity (Laplacian) term.
    PNtfields,
    /// NTFields: Eq. 12 alone.
    Ntfields,
    /// RRT-Connect over object poses, then OManip.
    RrtConnect,
    /// The JIST-like planner.
    Jist,
    /// The single-grasp JIST (a Jacobian-steered tree in joint space, one grasp, no regrasp):
    /// not a row of Table I.
    JistArm,
}

impl Method {
    /// The methods of Table I, in its row order.
    pub const TABLE_I: [Method; 5] =
        [Method::PomNetf, Method::PNtfields, Method::Ntfields, Method::RrtConnect, Method::Jist];

    /// Every method: Table I's, then [`Method::JistArm`].
    pub const ALL: [Method; 6] = [
        Method::PomNetf,
        Method::PNtfields,
        Method::Ntfields,
        Method::RrtConnect,
        Method::Jist,
        Method::JistArm,
    ];

    /// The kebab-case name (`pom-netf`, ..., `jist`, `jist-arm`).
    pub fn name(self) -> &'static str {
        match self {
            Method::PomNetf => "pom-netf",
            Method::PNtfields => "p-ntfields",
            Method::Ntfields => "ntfields",
            Method::RrtConnect => "rrt-connect",
            Method::Jist => "jist",
            Method::JistArm => "jist-arm",
        }
    }

    /// The method of a name, if any.
    pub fn parse(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The field variant of a field method; `None` for the sampling-based ones.
    pub fn variant(self) -> Option<Variant> {
        match self {
            Method::PomNetf => Some(Variant::PomNetf),
            Method::PNtfields => Some(Variant::PNtfields),
            Method::Ntfields => Some(Variant::Ntfields),
            Method::RrtConnect | Method::Jist | Method::JistArm => None,
        }
    }

    /// The method of a field variant.
    pub fn of_variant(variant: Variant) -> Method {
        match variant {
            Variant::PomNetf => Method::PomNetf,
            Variant::PNtfields => Method::PNtfields,
            Variant::Ntfields => Method::Ntfields,
        }
    }

    /// One line on what the method plans with (`--help`).
    pub fn about(self) -> &'static str {
        match self {
            Method::PomNetf => "The field planner on a POM-NeTF checkpoint",
            Method::PNtfields => "The field planner on a P-NTFields checkpoint",
            Method::Ntfields => "The field planner on an NTFields checkpoint",
            Method::RrtConnect => "RRT-Connect in SE(3), then OManip",
            Method::Jist => {
                "The JIST-based planner of Table I (a navigation function guiding a tree of \
                 object poses, then OManip)"
            }
            Method::JistArm => {
                "The single-grasp JIST (a Jacobian-steered tree in joint space, one grasp, no \
                 regrasp)"
            }
        }
    }

    /// The names of `methods`, comma-separated.
    pub fn names(methods: &[Method]) -> String {
        methods.iter().map(|m| m.name()).collect::<Vec<_>>().join(", ")
    }
}

impl clap::ValueEnum for Method {
    fn value_variants<'a>() -> &'a [Self] {
        &Method::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.name()).help(self.about()))
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
