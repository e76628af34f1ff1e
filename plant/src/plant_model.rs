//! The plant a design describes: a stiff or elastic tendon rig, or a serial chain with its output map.

use nalgebra::{DMatrix, DVector};

use crate::chain::{FramePointMap, Ta81TaskMap};
use crate::{
    ElasticTendonPositioner, NaturalSystem, OutputMap, SerialChain, StiffTendonPositioner,
    TendonGeometry,
};

/// The plant a design describes.
#[derive(Debug, Clone, PartialEq)]
pub enum PlantModel {
    /// Inextensible tendons (docs/models.md 2.1).
    TendonStiff(StiffTendonPositioner),
    /// Elastic tendons with slack (docs/models.md 2.2).
    TendonElastic(ElasticTendonPositioner),
    /// A serial chain with its output map (docs/models.md 3).
    Chain {
        /// The chain.
        chain: SerialChain,
        /// Its output map.
        output: ChainOutput,
    },
}

/// The output map of a chain plant.
#[derive(Debug, Clone, PartialEq)]
pub enum ChainOutput {
    /// `(x, y, z, phi_4)` of the [TA81] arm (docs/models.md 3).
    Ta81(Ta81TaskMap),
    /// Position of a point on the last link.
    Point(FramePointMap),
}

impl OutputMap for ChainOutput {
    fn ny(&self) -> usize {
        match self {
            Self::Ta81(h) => h.ny(),
            Self::Point(h) => h.ny(),
        }
    }
    fn nq_out(&self) -> usize {
        match self {
            Self::Ta81(h) => h.nq_out(),
            Self::Point(h) => h.nq_out(),
        }
    }
    fn output(&self, q: &[f64], y: &mut DVector<f64>) -> crate::Result<()> {
        match self {
            Self::Ta81(h) => h.output(q, y),
            Self::Point(h) => h.output(q, y),
        }
    }
    fn jacobian(&self, q: &[f64], j: &mut DMatrix<f64>) -> crate::Result<()> {
        match self {
            Self::Ta81(h) => h.jacobian(q, j),
            Self::Point(h) => h.jacobian(q, j),
        }
    }
    fn jacobian_dot_qd(&self, q: &[f64], qd: &[f64], out: &mut DVector<f64>) -> crate::Result<()> {
        match self {
            Self::Ta81(h) => h.jacobian_dot_qd(q, qd, out),
            Self::Point(h) => h.jacobian_dot_qd(q, qd, out),
        }
    }
}

impl PlantModel {
    /// The passage points and workspace of a tendon rig.
    pub fn tendon_geometry(&self) -> Option<&TendonGeometry> {
        match self {
            Self::TendonStiff(p) => Some(&p.geometry),
            Self::TendonElastic(p) => Some(&p.geometry),
            Self::Chain { .. } => None,
        }
    }

    /// The dynamics.
    pub fn system(&self) -> &dyn NaturalSystem {
        match self {
            Self::TendonStiff(p) => p,
            Self::TendonElastic(p) => p,
            Self::Chain { chain, .. } => chain,
        }
    }

    /// The output map.
    pub fn output(&self) -> &dyn OutputMap {
        match self {
            Self::TendonStiff(p) => p,
            Self::TendonElastic(p) => p,
            Self::Chain { output, .. } => output,
        }
    }

    /// Number of actuators: motors of a tendon rig, joints of a chain.
    pub fn n_actuators(&self) -> usize {
        match self {
            Self::TendonStiff(p) => p.n_tendons(),
            Self::TendonElastic(p) => p.n_tendons(),
            Self::Chain { chain, .. } => chain.nq(),
        }
    }
}
