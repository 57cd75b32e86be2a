//! The nominal timeline: every robot starts at t = 0 at its first point and follows its
//! path with the nominal motion and process times; zones are granted in order of
//! request time (ties by robot index), a request waits until no other robot holds any
//! of its zones. The waits found are the planned waits of the solution. Safety for any
//! timing follows from the zones, not from this simulation; it only sizes the waits.

/// One robot's path as the simulation sees it, per point.
#[derive(Clone, Debug, Default)]
pub struct Track {
    /// Motion time from the previous point (the first is ignored).
    pub time_from_prev: Vec<f64>,
    /// Process time at the point.
    pub process: Vec<f64>,
    /// Zones acquired before leaving the point.
    pub acquire: Vec<Vec<usize>>,
    /// Zones released on arriving at the point.
    pub release: Vec<Vec<usize>>,
}

/// What the simulation found.
#[derive(Clone, Debug, PartialEq)]
pub struct Timeline {
    /// Per robot, per point: the wait before leaving it.
    pub waits: Vec<Vec<f64>>,
    /// Per robot: when it is done (arrived at its last point, process included).
    pub finish: Vec<f64>,
    /// Per robot, per point: when it arrives there.
    pub arrive: Vec<Vec<f64>>,
}

/// The simulation got stuck: every unfinished robot waits for a zone another holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Deadlock {
    /// The waiting robots and the points they wait at.
    pub waiting: Vec<(usize, usize)>,
}

enum State {
    /// Moving to point `to`, arriving at `at`.
    Moving {
        to: usize,
        at: f64,
    },
    /// At point `p`, requesting its acquire list since `since`.
    Requesting {
        p: usize,
        since: f64,
    },
    Done,
}

/// Runs the nominal timeline of `tracks` with `zones` zones; requests at the same time
/// are granted by `rank` (lower first; robot index when `rank` is too short).
pub fn simulate(tracks: &[Track], zones: usize, rank: &[usize]) -> Result<Timeline, Deadlock> {
    let mut holder: Vec<Option<usize>> = vec![None; zones];
    let mut waits: Vec<Vec<f64>> = tracks.iter().map(|t| vec![0.0; t.process.len()]).collect();
    let mut arrive: Vec<Vec<f64>> = tracks.iter().map(|t| vec![0.0; t.process.len()]).collect();
    let mut finish = vec![0.0; tracks.len()];
    // After standing at point p (ready at `t`): request, leave, or finish.
    let after = |r: usize, p: usize, t: f64, finish: &mut Vec<f64>| -> State {
        let tr = &tracks[r];
        if !tr.acquire[p].is_empty() {
            State::Requesting { p, since: t }
        } else if p + 1 < tr.process.len() {
            State::Moving { to: p + 1, at: t + tr.time_from_prev[p + 1] }
        } else {
            finish[r] = t;
            State::Done
        }
    };
    let mut now = 0.0f64;
    let mut state: Vec<State> = Vec::with_capacity(tracks.len());
    for (r, tr) in tracks.iter().enumerate() {
        if tr.process.is_empty() {
            state.push(State::Done);
            continue;
        }
        let s = after(r, 0, tr.process[0], &mut finish);
        state.push(s);
    }
    loop {
        // The earliest arrival; then the grantable request with the earliest time.
        let arrival = state
            .iter()
            .enumerate()
            .filter_map(|(r, s)| match s {
                State::Moving { at, .. } => Some((*at, r)),
                _ => None,
            })
            .min_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        let grant = state
            .iter()
            .enumerate()
            .filter_map(|(r, s)| match s {
                State::Requesting { p, since } if tracks[r].acquire[*p].iter().all(|&z| holder.get(z).is_some_and(|h| h.is_none_or(|h| h == r))) => Some((*since, r)),
                _ => None,
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then(rank.get(a.1).unwrap_or(&a.1).cmp(rank.get(b.1).unwrap_or(&b.1))));
        // A grant happens at max(request, now) (the zones it waited for were freed by
        // the last event); an arrival at the same time comes first (it may free zones).
        match (arrival, grant) {
            (None, None) => {
                let waiting: Vec<(usize, usize)> = state
                    .iter()
                    .enumerate()
                    .filter_map(|(r, s)| match s {
                        State::Requesting { p, .. } => Some((r, *p)),
                        _ => None,
                    })
                    .collect();
                if waiting.is_empty() {
                    break;
                }
                return Err(Deadlock { waiting });
            }
            (Some((t, r)), g) if g.is_none_or(|(since, _)| t <= since.max(now)) => {
                let State::Moving { to, .. } = state[r] else { unreachable!("an arrival is a moving robot") };
                now = now.max(t);
                arrive[r][to] = t;
                for &z in &tracks[r].release[to] {
                    if let Some(h) = holder.get_mut(z) {
                        if *h == Some(r) {
                            *h = None;
                        }
                    }
                }
                state[r] = after(r, to, t + tracks[r].process[to], &mut finish);
            }
            (_, Some((since, r))) => {
                let State::Requesting { p, .. } = state[r] else { unreachable!("a grant is a requesting robot") };
                let t = since.max(now);
                now = t;
                waits[r][p] = t - since;
                for &z in &tracks[r].acquire[p] {
                    holder[z] = Some(r);
                }
                let tr = &tracks[r];
                state[r] = if p + 1 < tr.process.len() {
                    State::Moving { to: p + 1, at: t + tr.time_from_prev[p + 1] }
                } else {
                    finish[r] = t;
                    State::Done
                };
            }
            (Some(_), None) => unreachable!("covered by the arrival arm"),
        }
    }
    Ok(Timeline { waits, finish, arrive })
}
