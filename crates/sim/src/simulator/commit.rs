//! Stage 5, Commit (`physics.md` §4 "Commit"; `cbsimulator.cpp:943-953`,
//! `cbrobot.cpp:346-358`): STOPPED and FINISHED robots keep their pose, not even rotated; a
//! colliding robot keeps x, y and takes only the new heading; otherwise the next pose is taken.
use ciberpath_proto::{Point, RobotState};

use super::Simulator;
use crate::geometry::distance;
use crate::kinematics::Pose;

impl Simulator {
    /// Commit: blocked robots keep their pose, colliding ones take only the heading.
    pub(super) fn commit(&mut self) {
        let time = self.time;
        for r in self.robots.iter_mut().flatten() {
            if r.state == RobotState::Removed {
                continue;
            }
            let blocked = r.blocked();
            let collided = r.collided();
            if !blocked {
                r.stats.last_active_cycle = time;
                if !collided {
                    r.stats.distance += distance(
                        r.center(),
                        Point {
                            x: r.next.x,
                            y: r.next.y,
                        },
                    );
                }
            }
            r.pose = committed(r.pose, r.next, blocked, collided);
        }
    }
}

/// `cbRobot::commitNextPosition`: the pose after the commit stage.
fn committed(current: Pose, next: Pose, blocked: bool, collided: bool) -> Pose {
    if blocked {
        current
    } else if collided {
        Pose {
            theta: next.theta,
            ..current
        }
    } else {
        next
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commit_rules() {
        let cur = Pose {
            x: 1.0,
            y: 2.0,
            theta: 0.0,
        };
        let next = Pose {
            x: 1.1,
            y: 2.0,
            theta: 0.2,
        };
        assert_eq!(committed(cur, next, true, false), cur);
        assert_eq!(committed(cur, next, true, true), cur);
        assert_eq!(
            committed(cur, next, false, true),
            Pose {
                x: 1.0,
                y: 2.0,
                theta: 0.2
            }
        );
        assert_eq!(committed(cur, next, false, false), next);
    }
}
