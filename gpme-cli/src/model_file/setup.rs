//! A model file's study settings: drives, LuGre friction, initial state and integration.

use gpme::runtime::Settings;
use gpme::runtime::{Drive, LuGre, Profile, Stabilization, State};

use super::validate::joint_index;
use super::{CaseKind, DriveKind, FileError, ModelFile, ProfileKind, StabilisationKind, TargetEntry};

/// Baumgarte stabilisation as the tool applies it (`--stabilize baumgarte`).
pub const BAUMGARTE: Stabilization = Stabilization::Baumgarte { alpha: 20.0, beta: 20.0 };

/// Which friction cases a study runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrictionChoice {
    On,
    Off,
    Both,
}

/// A study's settings as read from a model file; absent sections mean no drives, no friction,
/// rest at `q = 0` and the paper's integration settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup<const N: usize> {
    pub drives: [Drive; N],
    /// LuGre parameters, when the file has them (`friction_lugre`).
    pub lugre: Option<[LuGre; N]>,
    pub initial: State<N>,
    pub settings: Settings,
    /// The cases `integration.cases` names, if it does.
    pub cases: Option<FrictionChoice>,
}

/// A validated target (every key its profile needs is present).
fn profile(t: &TargetEntry) -> Profile {
    let v = |x: Option<f64>| x.unwrap_or_default();
    let (from, to, t0, t1) = (v(t.from_rad), v(t.to_rad), v(t.t_start_s), v(t.t_end_s));
    match t.profile {
        ProfileKind::CosineRamp => Profile::CosineRamp { from, to, t0, t1 },
        ProfileKind::Ramp => Profile::Ramp { from, to, t0, t1 },
        ProfileKind::Step => Profile::Step { from, to, at: t0 },
        ProfileKind::Constant => Profile::Constant(v(t.value)),
    }
}

fn array<const N: usize>(v: &Option<Vec<f64>>) -> [f64; N] {
    std::array::from_fn(|j| v.as_ref().map_or(0.0, |v| v[j]))
}

impl ModelFile {
    /// The study settings for a model of `N` coordinates (the file's joint count).
    pub fn setup<const N: usize>(&self) -> Result<Setup<N>, FileError> {
        if self.dof() != N {
            return Err(FileError::new("joints", format!("has {} joints, the model has {N}", self.dof())));
        }
        let mut drives = [Drive::None; N];
        for (key, d) in self.drives.iter() {
            let Some(j) = joint_index(key, N) else { continue };
            drives[j] = match d.kind {
                DriveKind::Constant => Drive::Constant(d.torque_nm.or(d.force_n).unwrap_or_default()),
                DriveKind::Spring => Drive::Spring {
                    stiffness: d.stiffness_nm_per_rad.or(d.stiffness_n_per_m).unwrap_or_default(),
                    damping: d.damping.unwrap_or(0.0),
                    target: d.target.as_ref().map(profile).unwrap_or(Profile::Constant(0.0)),
                },
            };
        }
        let lugre = self.friction_lugre.as_ref().map(|f| {
            std::array::from_fn(|j| LuGre {
                mu_s: f.mu_s[j],
                mu_k: f.mu_k[j],
                sigma0: f.sigma0[j],
                sigma1: f.sigma1[j],
                sigma2: f.sigma2[j],
                stribeck_velocity: f.stribeck_velocity[j],
                // Eq. (8): torque mu f_n d / 2 on a revolute joint, force mu f_n on a prismatic one.
                lever: f.joint_diameter_m[j].map_or(1.0, |d| d / 2.0),
            })
        });
        let initial = match &self.initial {
            Some(i) => State { t: 0.0, q: array(&i.q), qd: array(&i.qd), z: array(&i.lugre_z) },
            None => State { t: 0.0, q: [0.0; N], qd: [0.0; N], z: [0.0; N] },
        };
        let mut settings = Settings::default();
        let mut cases = None;
        if let Some(i) = &self.integration {
            settings.h = i.h_s.unwrap_or(settings.h);
            settings.t_end = i.t_end_s.unwrap_or(settings.t_end);
            if let Some(s) = i.stabilisation {
                settings.stabilization = match s {
                    StabilisationKind::None => Stabilization::None,
                    StabilisationKind::Baumgarte => BAUMGARTE,
                    StabilisationKind::Projection => Stabilization::Projection,
                };
            }
            cases = i.cases.as_ref().map(|c| {
                match (c.contains(&CaseKind::WithFriction), c.contains(&CaseKind::WithoutFriction)) {
                    (true, true) => FrictionChoice::Both,
                    (true, false) => FrictionChoice::On,
                    _ => FrictionChoice::Off,
                }
            });
        }
        Ok(Setup { drives, lugre, initial, settings, cases })
    }
}
