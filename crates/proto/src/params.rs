//! Parameters files and the `<Parameters>` element (`physics.md` §15, `protocol.md` §3.3).
//!
//! [`Params::default`] gives the *effective* defaults of the original: the constructor values
//! with the built-in `SIMPARAM` string parsed over them.

/// Every attribute of `<Parameters>`, with the original's types.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Last cycle; 0 means untimed. Default 1800.
    pub sim_time: u32,
    /// Milliseconds per step in real time. Default 50.
    pub cycle_time: u32,
    /// Unused by the active scorers; sent in the Reply. Default 1350.
    pub key_time: u32,
    /// Compass σ in degrees. Default 2.
    pub compass_noise: f64,
    /// Beacon σ in degrees. Default 2.
    pub beacon_noise: f64,
    /// IR σ, additive on the 1/d scale. Default 0.1.
    pub obstacle_noise: f64,
    /// σ of the multiplicative motor gain, in percent. Default 1.5.
    pub motors_noise: f64,
    /// GPS sent. Default off.
    pub gps: bool,
    /// GPS σ in lab units. Default 0.5.
    pub gps_lin_noise: f64,
    /// GPS direction σ in degrees (direction never sent). Default 5.
    pub gps_dir_noise: f64,
    /// Beacon sensors sent. Default off.
    pub beacon_sensor: bool,
    /// Compass sent. Default on.
    pub compass_sensor: bool,
    /// `<Score>` sent. Default off.
    pub score_sensor: bool,
    /// GUI echo flag, never parsed from files. Default true.
    pub show_actions: bool,
    /// Maximum sensor requests per step. Default 0.
    pub n_requests_per_cycle: i32,
    /// IR sensors requestable.
    pub obstacle_requestable: bool,
    /// Beacon sensors requestable.
    pub beacon_requestable: bool,
    /// Compass requestable.
    pub compass_requestable: bool,
    /// Ground sensor requestable.
    pub ground_requestable: bool,
    /// Collision sensor requestable.
    pub collision_requestable: bool,
    /// IR latency in steps.
    pub obstacle_latency: u32,
    /// Beacon latency in steps.
    pub beacon_latency: u32,
    /// Compass latency in steps.
    pub compass_latency: u32,
    /// Ground latency in steps.
    pub ground_latency: u32,
    /// Collision latency in steps; read only from the attribute spelled `collisionLatency`.
    pub collision_latency: u32,
    /// Beacon half-aperture in radians. Default π.
    pub beacon_aperture: f64,
    /// Unused by the active scorers. Default 25.
    pub return_time_penalty: i32,
    /// Unused by the active scorers. Default 100.
    pub arrival_time_penalty: i32,
    /// Penalty per wall-collision edge. Default 2.
    pub collision_wall_penalty: i32,
    /// Penalty per robot-collision edge. Default 2.
    pub collision_robot_penalty: i32,
    /// Unused by the active scorers. Default 100.
    pub target_reward: i32,
    /// Unused by the active scorers. Default 100.
    pub home_reward: i32,
    /// `Lab=` path, written in the Reply only when set.
    pub lab: Option<String>,
    /// `Grid=` path, written in the Reply only when set.
    pub grid: Option<String>,
}
