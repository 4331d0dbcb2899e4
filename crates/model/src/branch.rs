//! The families of characteristic roots.

/// Which family a characteristic root belongs to. The names are those of
/// every output file (`roots.csv`, `bands.json`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Branch {
    /// Thermal root whose face expansions u_i, u_o move together.
    InPhase,
    /// Thermal root whose face expansions are opposite (Table 4): the one
    /// the 400 Hz mode drives unstable.
    AntiPhase,
    /// Any other root: a damped vibration mode of the caliper and disc.
    Mechanical,
    /// A root whose family could not be established (its continuation to
    /// weak coupling failed); written with its root, never dropped.
    Unlabelled,
}

impl Branch {
    /// Every branch, in output order.
    pub const ALL: [Branch; 4] = [Branch::AntiPhase, Branch::InPhase, Branch::Unlabelled, Branch::Mechanical];

    /// The name used in every output file.
    pub fn name(self) -> &'static str {
        match self {
            Branch::InPhase => "in-phase",
            Branch::AntiPhase => "anti-phase",
            Branch::Mechanical => "mechanical",
            Branch::Unlabelled => "unlabelled",
        }
    }

    /// Whether the root is one of the thermal pair (in- or anti-phase).
    pub fn is_thermal(self) -> bool {
        matches!(self, Branch::InPhase | Branch::AntiPhase)
    }

    /// Parses [`Self::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|b| b.name() == name)
    }
}
