//! The min(sum-max) multiple generalised TSP that every solver works on.

/// A node of a vehicle's graph (a configuration of a robot, a city of a TSP).
pub type NodeId = u32;

/// Travel cost between two nodes of one vehicle (seconds for robots, distance for TSPs).
/// Must be cheap: the local search calls it in its innermost loops.
pub trait NodeCost: Sync {
    /// Cost of going from node `a` to node `b` with vehicle `v`.
    fn cost(&self, v: usize, a: NodeId, b: NodeId) -> f64;
}

/// One vehicle (robot or salesman).
#[derive(Clone, Debug)]
pub struct Vehicle {
    /// Name for reports (the robot's name, "salesman 1", …).
    pub name: String,
    /// Start and end node; `None` for a closed tour without depot (plain GTSP).
    pub depot: Option<NodeId>,
    /// `options[c]`: the nodes this vehicle may use to serve cluster `c` (empty: not allowed).
    pub options: Vec<Vec<NodeId>>,
}

impl Vehicle {
    /// True when the vehicle may serve cluster `c`.
    #[inline]
    pub fn allows(&self, c: usize) -> bool {
        !self.options[c].is_empty()
    }
}

/// A problem instance: clusters to serve exactly once, vehicles, costs.
#[derive(Clone)]
pub struct Instance<C: NodeCost> {
    /// Name for reports.
    pub name: String,
    /// Names of the clusters (target ids, city numbers).
    pub cluster_names: Vec<String>,
    /// Service (process) time of each cluster, added to the serving vehicle's busy time.
    pub service: Vec<f64>,
    /// The vehicles.
    pub vehicles: Vec<Vehicle>,
    /// Node-to-node costs.
    pub cost: C,
    /// For each cluster, the other clusters nearest to it, closest first (the granular
    /// neighbourhood of the local search).
    pub neighbors: Vec<Vec<u32>>,
}

impl<C: NodeCost> Instance<C> {
    /// Builds an instance; `proximity(a, b)` ranks clusters for the neighbour lists
    /// (any symmetric dissimilarity; only the order matters), keeping `k` per cluster.
    pub fn new(name: String, cluster_names: Vec<String>, service: Vec<f64>, vehicles: Vec<Vehicle>, cost: C, k: usize, proximity: impl Fn(usize, usize) -> f64 + Sync) -> Self {
        use rayon::prelude::*;
        let n = cluster_names.len();
        let neighbors = (0..n)
            .into_par_iter()
            .map(|a| {
                let mut others: Vec<(f64, u32)> = (0..n).filter(|&b| b != a).map(|b| (proximity(a, b), b as u32)).collect();
                let keep = k.min(others.len());
                if keep < others.len() {
                    others.select_nth_unstable_by(keep, |x, y| x.0.total_cmp(&y.0));
                    others.truncate(keep);
                }
                others.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
                others.into_iter().map(|(_, b)| b).collect()
            })
            .collect();
        Self::with_neighbours(name, cluster_names, service, vehicles, cost, neighbors)
    }

    /// Builds an instance with neighbour lists computed by the caller (nearest first;
    /// e.g. from a spatial index, where [`Instance::new`]'s all-pairs ranking would cost
    /// more than the search's budget on tens of thousands of clusters).
    pub fn with_neighbours(name: String, cluster_names: Vec<String>, service: Vec<f64>, vehicles: Vec<Vehicle>, cost: C, neighbors: Vec<Vec<u32>>) -> Self {
        Instance { name, cluster_names, service, vehicles, cost, neighbors }
    }

    /// Number of clusters.
    pub fn n_clusters(&self) -> usize {
        self.cluster_names.len()
    }

    /// Clusters no vehicle may serve (the instance is infeasible when any exist).
    pub fn unserved_clusters(&self) -> Vec<usize> {
        (0..self.n_clusters()).filter(|&c| !self.vehicles.iter().any(|v| v.allows(c))).collect()
    }
}

/// One vehicle's tour: the clusters in order and the node chosen for each.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Route {
    /// Clusters in visiting order (the depot is implicit at both ends).
    pub clusters: Vec<u32>,
    /// The node serving each cluster (same length as `clusters`).
    pub nodes: Vec<NodeId>,
}

/// A complete assignment: one route per vehicle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    /// Routes, indexed like the instance's vehicles.
    pub routes: Vec<Route>,
}

impl Plan {
    /// Checks that every cluster is served exactly once, by an allowed vehicle, with one
    /// of its options. Returns the first problem found.
    pub fn check<C: NodeCost>(&self, inst: &Instance<C>) -> Result<(), String> {
        if self.routes.len() != inst.vehicles.len() {
            return Err(format!("{} routes for {} vehicles", self.routes.len(), inst.vehicles.len()));
        }
        let mut seen = vec![false; inst.n_clusters()];
        for (v, r) in self.routes.iter().enumerate() {
            if r.clusters.len() != r.nodes.len() {
                return Err(format!("route {v}: {} clusters but {} nodes", r.clusters.len(), r.nodes.len()));
            }
            for (&c, &node) in r.clusters.iter().zip(&r.nodes) {
                let c = c as usize;
                if c >= seen.len() {
                    return Err(format!("route {v}: cluster {c} does not exist"));
                }
                if std::mem::replace(&mut seen[c], true) {
                    return Err(format!("cluster {} is served twice", inst.cluster_names[c]));
                }
                if !inst.vehicles[v].options[c].contains(&node) {
                    return Err(format!("cluster {} served by {} with node {node}, which is not one of its options", inst.cluster_names[c], inst.vehicles[v].name));
                }
            }
        }
        if let Some(c) = seen.iter().position(|s| !s) {
            return Err(format!("cluster {} is not served", inst.cluster_names[c]));
        }
        Ok(())
    }
}
