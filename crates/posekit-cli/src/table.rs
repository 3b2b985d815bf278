//! Delimited numeric text and number formatting, from `posekit-traj` (where the readers
//! that use them live), under the name the commands have used for it.

pub use posekit_traj::text::*;
