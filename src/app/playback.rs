//! Playback in the app: a clock over the shared [`Timeline`].

pub use crate::timeline::{Activity, Timeline};

/// The play state: a clock over a timeline.
#[derive(Clone, Debug)]
pub struct Player {
    /// Current time in the cycle, seconds.
    pub time: f64,
    /// Playing or paused.
    pub playing: bool,
    /// Speed factor (1 = real time).
    pub speed: f64,
    /// Start over at the end.
    pub looping: bool,
}

impl Default for Player {
    fn default() -> Self {
        Player { time: 0.0, playing: false, speed: 1.0, looping: true }
    }
}

/// The speeds offered in the playback bar.
pub const SPEEDS: [f64; 7] = [0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 10.0];

impl Player {
    /// Advances the clock by `dt` seconds of wall time in a cycle of `cycle` seconds.
    pub fn advance(&mut self, dt: f64, cycle: f64) {
        if !self.playing || cycle <= 0.0 {
            return;
        }
        self.time += dt * self.speed;
        if self.time >= cycle {
            if self.looping {
                self.time %= cycle;
            } else {
                self.time = cycle;
                self.playing = false;
            }
        }
    }

    /// Toggles play/pause; playing from the end starts over.
    pub fn toggle(&mut self, cycle: f64) {
        self.playing = !self.playing;
        if self.playing && self.time >= cycle {
            self.time = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_player_loops() {
        let mut p = Player { playing: true, ..Player::default() };
        p.advance(2.5, 2.0);
        assert!((p.time - 0.5).abs() < 1e-12);
        p.looping = false;
        p.advance(5.0, 2.0);
        assert_eq!(p.time, 2.0);
        assert!(!p.playing);
    }
}
