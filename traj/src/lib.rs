//! traj (placeholder)
