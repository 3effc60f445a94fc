//! SWRL rules as Ontologenius reads them from RDF/XML (`swrl:Imp` with a body and a head of
//! class, individual- and data-valued property, same/different individual, data range and
//! built-in atoms), matched against the agent's visible facts and types.
//!
//! A rule fires forward from a new fact or type that matches one of its body atoms (the
//! other atoms joined from that binding), and a conclusion is re-derivable when some binding
//! of the body holds (DRed's second phase), so rules are incremental like every other rule.

use super::axioms::{ReadAxioms, list, values};
use super::words::{W, Words};
use crate::kb::snapshot::Snapshot;
use crate::vocab::{TermData, TermId};
use rustc_hash::FxHashMap;

/// An atom's argument: a variable (by number) or a term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Arg {
    Var(usize),
    Term(TermId),
}

/// A comparison built-in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Builtin {
    Equal,
    NotEqual,
    LessThan,
    LessThanOrEqual,
    GreaterThan,
    GreaterThanOrEqual,
}

/// One atom of a rule.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum RuleAtom {
    /// `C(x)`, C a named class or a class expression.
    Class(TermId, Arg),
    /// `p(x, y)`, an object or data property.
    Prop(TermId, Arg, Arg),
    /// `sameAs(x, y)`.
    Same(Arg, Arg),
    /// `differentFrom(x, y)` (asserted).
    Different(Arg, Arg),
    /// `D(v)`: a literal of a datatype.
    DataRange(TermId, Arg),
    /// A comparison of literals.
    Builtin(Builtin, Vec<Arg>),
}

/// A rule: every binding of the body's variables that satisfies the body satisfies the head.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Rule {
    /// The `swrl:Imp` node.
    pub node: TermId,
    pub body: Vec<RuleAtom>,
    pub head: Vec<RuleAtom>,
    /// The variables, by number.
    pub vars: Vec<TermId>,
}

/// An agent's rules, indexed by the class and property of their atoms.
#[derive(Debug, Clone, Default)]
pub(crate) struct SwrlRules {
    pub rules: Vec<Rule>,
    /// Body atoms by class: (rule, atom).
    pub body_by_class: FxHashMap<TermId, Vec<(usize, usize)>>,
    /// Body atoms by property.
    pub body_by_prop: FxHashMap<TermId, Vec<(usize, usize)>>,
    /// Head atoms by class, by property, and the `sameAs` heads: (rule, atom).
    pub head_by_class: FxHashMap<TermId, Vec<(usize, usize)>>,
    pub head_by_prop: FxHashMap<TermId, Vec<(usize, usize)>>,
    pub head_same: Vec<(usize, usize)>,
}

/// Reads the `swrl:Imp` rules of `kb`; a rule with an atom it cannot read, or a head
/// variable its body does not bind, is counted as left out.
pub(crate) fn read(kb: &Snapshot, words: &Words, report: &mut ReadAxioms) -> SwrlRules {
    let mut out = SwrlRules::default();
    let (Some(imp), Some(ty)) = (words.id(W::Imp), Some(crate::vocab::Voc::Type.id())) else {
        return out;
    };
    let mut nodes: Vec<TermId> = kb
        .entities()
        .filter(|(_, e)| e.extra.contains(&(ty, imp)))
        .map(|(id, _)| id)
        .collect();
    nodes.sort_unstable();
    for node in nodes {
        match read_rule(kb, words, node) {
            Ok(rule) => {
                let r = out.rules.len();
                for (i, a) in rule.body.iter().enumerate() {
                    match a {
                        RuleAtom::Class(c, _) => {
                            out.body_by_class.entry(*c).or_default().push((r, i))
                        }
                        RuleAtom::Prop(p, ..) => {
                            out.body_by_prop.entry(*p).or_default().push((r, i))
                        }
                        _ => {}
                    }
                }
                for (i, a) in rule.head.iter().enumerate() {
                    match a {
                        RuleAtom::Class(c, _) => {
                            out.head_by_class.entry(*c).or_default().push((r, i))
                        }
                        RuleAtom::Prop(p, ..) => {
                            out.head_by_prop.entry(*p).or_default().push((r, i))
                        }
                        RuleAtom::Same(..) => out.head_same.push((r, i)),
                        _ => {}
                    }
                }
                out.rules.push(rule);
                *report.used.entry("SWRL rule".into()).or_default() += 1;
            }
            Err(why) => {
                *report
                    .left_out
                    .entry(format!("SWRL rule ({why})"))
                    .or_default() += 1;
            }
        }
    }
    out
}

fn read_rule(kb: &Snapshot, words: &Words, node: TermId) -> Result<Rule, &'static str> {
    let mut rule = Rule {
        node,
        body: Vec::new(),
        head: Vec::new(),
        vars: Vec::new(),
    };
    let first = |w: W| words.id(w).and_then(|p| values(kb, node, p).next());
    let body = first(W::Body).ok_or("no body")?;
    let head = first(W::Head).ok_or("no head")?;
    for (list_node, is_body) in [(body, true), (head, false)] {
        let atoms = list(kb, words, list_node).ok_or("an atom list that is not a list")?;
        for a in atoms {
            let atom = read_atom(kb, words, a, &mut rule.vars)?;
            if is_body {
                rule.body.push(atom);
            } else {
                rule.head.push(atom);
            }
        }
    }
    let bound: Vec<usize> = rule.body.iter().flat_map(vars_of).collect();
    if rule
        .head
        .iter()
        .flat_map(vars_of)
        .any(|v| !bound.contains(&v))
    {
        return Err("a head variable the body does not bind");
    }
    if rule.head.iter().any(|a| {
        matches!(
            a,
            RuleAtom::Builtin(..) | RuleAtom::Different(..) | RuleAtom::DataRange(..)
        )
    }) {
        return Err("a head atom that concludes no fact");
    }
    Ok(rule)
}

fn vars_of(a: &RuleAtom) -> Vec<usize> {
    let args: Vec<Arg> = match a {
        RuleAtom::Class(_, x) | RuleAtom::DataRange(_, x) => vec![*x],
        RuleAtom::Prop(_, x, y) | RuleAtom::Same(x, y) | RuleAtom::Different(x, y) => vec![*x, *y],
        RuleAtom::Builtin(_, args) => args.clone(),
    };
    args.into_iter()
        .filter_map(|a| match a {
            Arg::Var(v) => Some(v),
            Arg::Term(_) => None,
        })
        .collect()
}

fn read_atom(
    kb: &Snapshot,
    words: &Words,
    a: TermId,
    vars: &mut Vec<TermId>,
) -> Result<RuleAtom, &'static str> {
    let get = |w: W| words.id(w).and_then(|p| values(kb, a, p).next());
    let ty = crate::vocab::Voc::Type.id();
    let kind = values(kb, a, ty)
        .filter_map(|t| words.word(t))
        .find(|w| {
            matches!(
                w,
                W::ClassAtom
                    | W::IndividualPropertyAtom
                    | W::DatavaluedPropertyAtom
                    | W::SameIndividualAtom
                    | W::DifferentIndividualsAtom
                    | W::DataRangeAtom
                    | W::BuiltinAtom
            )
        })
        .ok_or("an atom of an unknown kind")?;
    let mut arg = |w: W| -> Result<Arg, &'static str> {
        let t = get(w).ok_or("an atom without its argument")?;
        Ok(as_arg(kb, words, t, vars))
    };
    Ok(match kind {
        W::ClassAtom => RuleAtom::Class(
            get(W::ClassPredicate).ok_or("no class")?,
            arg(W::Argument1)?,
        ),
        W::IndividualPropertyAtom | W::DatavaluedPropertyAtom => RuleAtom::Prop(
            get(W::PropertyPredicate).ok_or("no property")?,
            arg(W::Argument1)?,
            arg(W::Argument2)?,
        ),
        W::SameIndividualAtom => RuleAtom::Same(arg(W::Argument1)?, arg(W::Argument2)?),
        W::DifferentIndividualsAtom => RuleAtom::Different(arg(W::Argument1)?, arg(W::Argument2)?),
        W::DataRangeAtom => RuleAtom::DataRange(
            get(W::DataRange).ok_or("no data range")?,
            arg(W::Argument1)?,
        ),
        _ => {
            let builtin = match get(W::Builtin).and_then(|b| words.word(b)) {
                Some(W::Equal) => Builtin::Equal,
                Some(W::NotEqual) => Builtin::NotEqual,
                Some(W::LessThan) => Builtin::LessThan,
                Some(W::LessThanOrEqual) => Builtin::LessThanOrEqual,
                Some(W::GreaterThan) => Builtin::GreaterThan,
                Some(W::GreaterThanOrEqual) => Builtin::GreaterThanOrEqual,
                _ => return Err("a built-in other than the comparisons"),
            };
            let items = get(W::Arguments)
                .and_then(|l| list(kb, words, l))
                .ok_or("a built-in without its arguments")?;
            let args = items
                .into_iter()
                .map(|t| as_arg(kb, words, t, vars))
                .collect();
            RuleAtom::Builtin(builtin, args)
        }
    })
}

/// A term as an argument: a variable when typed `swrl:Variable`.
fn as_arg(kb: &Snapshot, words: &Words, t: TermId, vars: &mut Vec<TermId>) -> Arg {
    let ty = crate::vocab::Voc::Type.id();
    let is_var = words
        .id(W::Variable)
        .is_some_and(|v| values(kb, t, ty).any(|x| x == v));
    if !is_var {
        return Arg::Term(t);
    }
    match vars.iter().position(|v| *v == t) {
        Some(i) => Arg::Var(i),
        None => {
            vars.push(t);
            Arg::Var(vars.len() - 1)
        }
    }
}

/// A binding of a rule's variables.
pub(crate) type Binding = Vec<Option<TermId>>;

/// What the matcher needs to know of the agent.
pub(crate) struct Facts<'a> {
    pub kb: &'a Snapshot,
    pub same_as: Option<TermId>,
    pub different_from: Option<TermId>,
}

/// The most bindings one match explores: a rule that joins too much stops there.
const MAX_STEPS: usize = 100_000;

impl Facts<'_> {
    fn value(b: &Binding, a: Arg) -> Option<TermId> {
        match a {
            Arg::Term(t) => Some(t),
            Arg::Var(v) => b[v],
        }
    }

    /// Binds `a` to `t` (false when it is bound to something else).
    fn bind(b: &mut Binding, a: Arg, t: TermId) -> bool {
        match a {
            Arg::Term(x) => x == t,
            Arg::Var(v) => match b[v] {
                Some(x) => x == t,
                None => {
                    b[v] = Some(t);
                    true
                }
            },
        }
    }

    /// Binds the arguments of atom `a` from a fact matching it: a type (`o` the class's
    /// instance) or a relation (`s p o`).
    pub(crate) fn bind_fact(b: &mut Binding, a: &RuleAtom, s: TermId, o: TermId) -> bool {
        match a {
            RuleAtom::Class(_, x) => Self::bind(b, *x, s),
            RuleAtom::Prop(_, x, y) | RuleAtom::Same(x, y) => {
                Self::bind(b, *x, s) && Self::bind(b, *y, o)
            }
            _ => false,
        }
    }

    /// Calls `found` with every binding extending `b` that satisfies the atoms of `body`
    /// not in `done`; stops early when `found` returns false (and then returns false).
    pub(crate) fn solve(
        &self,
        body: &[RuleAtom],
        done: &mut [bool],
        b: &mut Binding,
        found: &mut dyn FnMut(&Binding) -> bool,
    ) -> bool {
        let mut steps = 0;
        self.solve_from(body, done, b, found, &mut steps)
    }

    fn solve_from(
        &self,
        body: &[RuleAtom],
        done: &mut [bool],
        b: &mut Binding,
        found: &mut dyn FnMut(&Binding) -> bool,
        steps: &mut usize,
    ) -> bool {
        *steps += 1;
        if *steps > MAX_STEPS {
            return false;
        }
        let Some(i) = next_atom(body, done, b) else {
            return found(b);
        };
        done[i] = true;
        let mut go_on = true;
        let (ax, ay) = args2(&body[i]);
        for (x, y) in self.matches(&body[i], b) {
            let saved = b.clone();
            let bound =
                x.is_none_or(|x| Self::bind(b, ax, x)) && y.is_none_or(|y| Self::bind(b, ay, y));
            if bound {
                go_on = self.solve_from(body, done, b, found, steps);
            }
            *b = saved;
            if !go_on {
                break;
            }
        }
        done[i] = false;
        go_on
    }

    /// The ways atom `a` holds under `b`: the values to give its unbound first and second
    /// arguments (`None` where bound already); one `(None, None)` for a check that holds.
    fn matches(&self, a: &RuleAtom, b: &Binding) -> Vec<(Option<TermId>, Option<TermId>)> {
        let kb = self.kb;
        let check = |ok: bool| if ok { vec![(None, None)] } else { Vec::new() };
        match a {
            RuleAtom::Class(c, x) => match Self::value(b, *x) {
                Some(i) => check(kb.has_type(i, *c)),
                None => kb.instances(*c).iter().map(|i| (Some(*i), None)).collect(),
            },
            RuleAtom::Prop(_, x, y) | RuleAtom::Same(x, y) => {
                let p = match a {
                    RuleAtom::Prop(p, ..) => Some(*p),
                    _ => self.same_as,
                };
                let Some(p) = p else { return Vec::new() };
                match (Self::value(b, *x), Self::value(b, *y)) {
                    (Some(s), Some(o)) => check(kb.holds(s, p, o)),
                    (Some(s), None) => kb.objects(s, p).map(|o| (None, Some(o))).collect(),
                    (None, Some(o)) => kb.subjects(p, o).map(|s| (Some(s), None)).collect(),
                    (None, None) => kb
                        .entities()
                        .flat_map(|(s, e)| e.out_with(p).iter().map(move |e| (Some(s), Some(e.o))))
                        .collect(),
                }
            }
            RuleAtom::Different(x, y) => check(
                match (Self::value(b, *x), Self::value(b, *y), self.different_from) {
                    (Some(s), Some(o), Some(d)) => {
                        values(kb, s, d).any(|z| z == o) || values(kb, o, d).any(|z| z == s)
                    }
                    _ => false,
                },
            ),
            RuleAtom::DataRange(d, x) => check(Self::value(b, *x).is_some_and(|v| {
                matches!(kb.terms.get(v), TermData::Literal(l)
                    if kb.terms.iri_of(*d).is_some_and(|dt| *dt == *l.datatype))
            })),
            RuleAtom::Builtin(f, args) => {
                let vals: Option<Vec<TermId>> = args.iter().map(|a| Self::value(b, *a)).collect();
                check(vals.is_some_and(|v| v.len() == 2 && compare(kb, *f, v[0], v[1])))
            }
        }
    }
}

/// The first two arguments of an atom (a placeholder where it has fewer).
fn args2(a: &RuleAtom) -> (Arg, Arg) {
    let none = Arg::Term(TermId(u32::MAX));
    match a {
        RuleAtom::Class(_, x) | RuleAtom::DataRange(_, x) => (*x, none),
        RuleAtom::Prop(_, x, y) | RuleAtom::Same(x, y) | RuleAtom::Different(x, y) => (*x, *y),
        RuleAtom::Builtin(..) => (none, none),
    }
}

/// The next atom to match: a check (every argument bound) first, then a property with one
/// bound argument, then a class; a built-in or other test waits for its arguments. `None`
/// when every atom is matched.
fn next_atom(body: &[RuleAtom], done: &[bool], b: &Binding) -> Option<usize> {
    let rank = |a: &RuleAtom| {
        let free = vars_of(a).into_iter().filter(|v| b[*v].is_none()).count();
        match a {
            _ if free == 0 => 0,
            RuleAtom::Builtin(..) | RuleAtom::DataRange(..) | RuleAtom::Different(..) => 100,
            RuleAtom::Prop(..) | RuleAtom::Same(..) if free == 1 => 1,
            RuleAtom::Class(..) => 2,
            _ => 3,
        }
    };
    (0..body.len())
        .filter(|i| !done[*i])
        .min_by_key(|i| (rank(&body[*i]), *i))
}

/// A built-in comparison of two terms: numbers by value, other literals by lexical form.
fn compare(kb: &Snapshot, f: Builtin, a: TermId, b: TermId) -> bool {
    use std::cmp::Ordering;
    let lexical = |t: TermId| match kb.terms.get(t) {
        TermData::Literal(l) => Some(l.value.to_string()),
        _ => None,
    };
    let ord = match (lexical(a), lexical(b)) {
        (Some(x), Some(y)) => match (x.trim().parse::<f64>(), y.trim().parse::<f64>()) {
            (Ok(x), Ok(y)) => x.partial_cmp(&y),
            _ => Some(x.cmp(&y)),
        },
        _ => (a == b).then_some(Ordering::Equal),
    };
    match (f, ord) {
        (Builtin::Equal, Some(o)) => o == Ordering::Equal,
        (Builtin::NotEqual, o) => o != Some(Ordering::Equal),
        (Builtin::LessThan, Some(o)) => o == Ordering::Less,
        (Builtin::LessThanOrEqual, Some(o)) => o != Ordering::Greater,
        (Builtin::GreaterThan, Some(o)) => o == Ordering::Greater,
        (Builtin::GreaterThanOrEqual, Some(o)) => o != Ordering::Less,
        _ => false,
    }
}
