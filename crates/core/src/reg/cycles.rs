//! Exact projections of references whose variables form a cycle (arc consistency is exact only
//! on trees): each connected component of the binary patterns that has a cycle is solved by
//! enumerating its solutions, each variable's values drawn from the neighbour lists of a
//! variable assigned before it (not from its whole domain), so that the work follows the
//! number of solutions rather than the product of the domains.
//!
//! Bounded: past [`MAX_STEPS`] the enumeration gives way to one search per value not yet seen
//! in a solution (stopping at its first solution), and past that bound again the component
//! keeps its arc-consistent domains, which may only over-count bindings — a reference is then
//! never taken for unique when it is not.

use super::bits::Bits;
use super::index::Neighbours;
use super::matcher::Matcher;
use crate::vocab::TermId;

/// The work a component may take in each of the two modes.
const MAX_STEPS: usize = 200_000;

/// Patterns from one variable to earlier ones that a step keeps on the stack.
const LINKS: usize = 8;

/// A binary pattern `(v p w)` between two variables.
type Edge = (usize, TermId, usize);

/// How one variable of a plan gets its values.
struct Step {
    var: usize,
    /// The patterns between it and earlier variables: the neighbour table that lists, from
    /// the earlier variable's value, the values each allows, and that variable's position in
    /// the plan. The shortest list gives the candidates, the others check them; none (the
    /// first variable): its whole domain.
    links: Vec<(Neighbours, usize)>,
}

/// Narrows `domains` to the exact projections on every cyclic component of `edges` (the
/// domains are arc-consistent and non-empty on entry). A component without solution empties
/// every domain: the reference matches nothing.
pub(crate) fn exact_support(m: &Matcher<'_>, domains: &mut [Bits], edges: &[Edge]) {
    for (vars, comp) in components(domains.len(), edges) {
        if comp.len() < vars.len() {
            continue; // a tree: arc consistency was exact
        }
        let Some(found) = solve_component(m, domains, &vars, &comp) else {
            continue; // too long: keep the arc-consistent domains
        };
        if found.iter().any(Bits::is_empty) {
            domains.iter_mut().for_each(Bits::clear_all);
            return;
        }
        for (v, s) in vars.iter().zip(found) {
            domains[*v] = s;
        }
    }
}

/// The connected components of the binary patterns: their variables and their patterns.
fn components(n: usize, edges: &[Edge]) -> Vec<(Vec<usize>, Vec<Edge>)> {
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    for &(v, _, w) in edges {
        let (a, b) = (find(&mut parent, v), find(&mut parent, w));
        parent[a] = b;
    }
    let mut out: Vec<(usize, Vec<usize>, Vec<Edge>)> = Vec::new();
    for &e in edges {
        let root = find(&mut parent, e.0);
        match out.iter_mut().find(|c| c.0 == root) {
            Some(c) => c.2.push(e),
            None => out.push((root, Vec::new(), vec![e])),
        }
    }
    for c in &mut out {
        let mut vars: Vec<usize> = c.2.iter().flat_map(|e| [e.0, e.2]).collect();
        vars.sort_unstable();
        vars.dedup();
        c.1 = vars;
    }
    out.into_iter().map(|(_, v, e)| (v, e)).collect()
}

/// Each variable's values in some solution of one component (positions as in `vars`), or
/// `None` when both modes ran out of steps.
fn solve_component(
    m: &Matcher<'_>,
    domains: &[Bits],
    vars: &[usize],
    edges: &[Edge],
) -> Option<Vec<Bits>> {
    let n = m.index().len();
    let mut found: Vec<Bits> = vec![Bits::empty(n); domains.len()];
    let root = *vars
        .iter()
        .min_by_key(|v| domains[**v].count())
        .expect("a component has variables");
    let plan = plan(m, domains, vars, edges, root);
    let missing = vars.iter().map(|v| domains[*v].count()).sum();
    let mut run = Run::new(m, domains, &plan, &mut found, missing, false);
    let complete = run.extend(0, None).is_some();
    let missing = run.missing;
    if !complete {
        // one search per value not yet in a solution, from that value
        for &v in vars {
            let plan = self::plan(m, domains, vars, edges, v);
            for x in domains[v].iter() {
                if found[v].get(x) {
                    continue;
                }
                let mut run = Run::new(m, domains, &plan, &mut found, missing, true);
                run.extend(0, Some(x))?;
            }
        }
    }
    Some(
        vars.iter()
            .map(|v| std::mem::take(&mut found[*v]))
            .collect(),
    )
}

/// The order in which a component's variables are assigned, from `root`: next, the variable
/// with most patterns to those already placed (then the smaller domain), its values listed by
/// a neighbour table from one of them.
fn plan(
    m: &Matcher<'_>,
    domains: &[Bits],
    vars: &[usize],
    edges: &[Edge],
    root: usize,
) -> Vec<Step> {
    let mut placed: Vec<usize> = vec![root];
    let mut plan = vec![Step {
        var: root,
        links: Vec::new(),
    }];
    while placed.len() < vars.len() {
        let links = |v: usize| {
            edges
                .iter()
                .filter(|(s, _, o)| {
                    (*s == v && placed.contains(o)) || (*o == v && placed.contains(s))
                })
                .count()
        };
        let next = *vars
            .iter()
            .filter(|v| !placed.contains(v))
            .max_by_key(|v| (links(**v), std::cmp::Reverse(domains[**v].count())))
            .expect("a variable is left");
        let position = |u: usize| placed.iter().position(|p| *p == u).expect("placed");
        let mut links = Vec::new();
        for &(s, p, o) in edges {
            let (other, subject) = if s == next && placed.contains(&o) {
                (o, true)
            } else if o == next && placed.contains(&s) {
                (s, false)
            } else {
                continue;
            };
            // next is the subject: its values are the subjects of (p, other), forward
            links.push((m.table(p, subject), position(other)));
        }
        placed.push(next);
        plan.push(Step { var: next, links });
    }
    plan
}

/// One enumeration over a plan.
struct Run<'a, 'm> {
    m: &'a Matcher<'m>,
    domains: &'a [Bits],
    plan: &'a [Step],
    values: Vec<usize>,
    found: &'a mut [Bits],
    /// Values of the domains not yet seen in a solution: the enumeration stops at 0.
    missing: usize,
    steps: usize,
    /// Stop at the first solution (the per-value mode).
    first_only: bool,
}

impl<'a, 'm> Run<'a, 'm> {
    /// A run of `plan` with no value assigned, `missing` values still to find, no step taken.
    fn new(
        m: &'a Matcher<'m>,
        domains: &'a [Bits],
        plan: &'a [Step],
        found: &'a mut [Bits],
        missing: usize,
        first_only: bool,
    ) -> Self {
        Run {
            m,
            domains,
            plan,
            values: vec![usize::MAX; plan.len()],
            found,
            missing,
            steps: 0,
            first_only,
        }
    }

    /// Extends the assignment from position `at`; `Some(true)` when a solution was found and
    /// the run should stop, `None` when out of steps. `root` fixes the first variable's value.
    fn extend(&mut self, at: usize, root: Option<usize>) -> Option<bool> {
        let (plan, domains) = (self.plan, self.domains);
        if at == plan.len() {
            for (step, x) in plan.iter().zip(&self.values) {
                if !self.found[step.var].get(*x) {
                    self.found[step.var].set(*x);
                    self.missing -= 1;
                }
            }
            return Some(self.first_only || self.missing == 0);
        }
        let step = &plan[at];
        let (kb, index) = (self.m.kb(), self.m.index());
        // the values the patterns to earlier variables allow, for their current values: the
        // shortest list gives the candidates, the others check them
        let mut buffer: [&[u32]; LINKS] = [&[]; LINKS];
        let mut spilled = Vec::new();
        let allowed: &mut [&[u32]] = if step.links.len() <= LINKS {
            for (slot, (table, other)) in buffer.iter_mut().zip(&step.links) {
                *slot = table.get(kb, index, self.values[*other]);
            }
            &mut buffer[..step.links.len()]
        } else {
            spilled.extend(
                step.links
                    .iter()
                    .map(|(table, other)| table.get(kb, index, self.values[*other])),
            );
            &mut spilled
        };
        let shortest = (0..allowed.len()).min_by_key(|i| allowed[*i].len());
        if let Some(i) = shortest {
            allowed.swap(0, i);
        }
        let (from, allowed) = match allowed.split_first() {
            Some((first, rest)) => (Some(*first), rest),
            None => (None, &[][..]),
        };
        let visit = |x: usize, run: &mut Self| -> Option<bool> {
            run.steps += 1;
            if run.steps > MAX_STEPS {
                return None;
            }
            if !domains[step.var].get(x) {
                return Some(false);
            }
            let value = crate::num::u32_of(x, "individuals");
            if !allowed.iter().all(|a| a.binary_search(&value).is_ok()) {
                return Some(false);
            }
            run.values[at] = x;
            run.extend(at + 1, None)
        };
        match (from, root) {
            (_, Some(x)) => visit(x, self),
            (None, None) => {
                for x in domains[step.var].iter() {
                    if visit(x, self)? {
                        return Some(true);
                    }
                }
                Some(false)
            }
            (Some(list), None) => {
                for &x in list {
                    if visit(x as usize, self)? {
                        return Some(true);
                    }
                }
                Some(false)
            }
        }
    }
}
