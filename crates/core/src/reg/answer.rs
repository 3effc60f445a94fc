//! From a search's result to the answer a caller reads: the triples in reading order (with
//! variables and with entities), the variables' entities, the remaining distractors and the
//! English text.

use super::bits::Bits;
use super::index::RegIndex;
use super::problem::{Problem, variable};
use super::realise::{self, Reading};
use super::search::Key;
use super::{ExprTriple, Expression, RegAnswer};
use crate::grammar::english;
use crate::kb::snapshot::Snapshot;
use crate::vocab::{Name, NameReader, TermId};
use std::collections::BTreeMap;
use std::sync::LazyLock;

/// A node the search returns, with what is needed to read it.
pub(crate) struct Found<'a> {
    pub kb: &'a Snapshot,
    pub index: &'a RegIndex,
    pub problem: &'a Problem,
    /// The chosen triples in path order.
    pub keys: &'a [Key],
    /// Entity of each variable.
    pub vars: &'a [TermId],
    /// Bindings of each variable.
    pub proj: &'a [Bits],
    pub cost: f64,
    pub success: bool,
    pub nodes: usize,
    pub budget_exhausted: bool,
}

fn name(kb: &Snapshot, e: TermId) -> Name {
    Name::from(kb.name(e))
}

/// The names of the answer's entities, read under one lock of the interner.
struct Names<'a>(NameReader<'a>);

impl Names<'_> {
    fn of(&self, e: TermId) -> Name {
        Name::from(self.0.display(e))
    }
}

/// The predicate of typing triples.
fn is_a() -> Name {
    static IS_A: LazyLock<Name> = LazyLock::new(|| Name::from("isA"));
    IS_A.clone()
}

impl Found<'_> {
    /// The answer for this node.
    pub(crate) fn answer(&self) -> RegAnswer {
        if self.problem.brief {
            return self.verdict();
        }
        let (kb, vars) = (self.kb, self.vars);
        let reading = Reading::new(kb, self.index, self.problem, self.keys, vars, self.proj);
        let order = reading.order();
        let names = reading.var_names(&order);
        let text = if english::speaks(&self.index.language) {
            realise::render(&reading)
        } else {
            String::new()
        };
        let entity = Names(kb.terms().names());
        let name_of = |e: TermId| match vars.iter().position(|v| *v == e) {
            Some(i) => names[i].clone(),
            None => entity.of(e),
        };
        let triples = order
            .iter()
            .map(|k| {
                let p = match k.p {
                    None => is_a(),
                    Some(p) => entity.of(p),
                };
                ExprTriple {
                    pattern: [name_of(k.s), p.clone(), name_of(k.o)],
                    concrete: [entity.of(k.s), p, entity.of(k.o)],
                }
            })
            .collect();
        let entities = vars
            .iter()
            .zip(&names)
            .filter(|(e, _)| e.0 != u32::MAX)
            .map(|(e, n)| (n.clone(), entity.of(*e)))
            .collect();
        let mut answer = self.verdict_with(&entity);
        answer.expression.triples = triples;
        answer.expression.entities = entities;
        answer.expression.text = text;
        answer
    }

    /// The answer without its expression: the verdict, the cost, the distractors.
    fn verdict(&self) -> RegAnswer {
        self.verdict_with(&Names(self.kb.terms().names()))
    }

    fn verdict_with(&self, entity: &Names<'_>) -> RegAnswer {
        let target = self.problem.target;
        let distractors = self.proj[0]
            .iter()
            .map(|x| self.index.universe[x])
            .filter(|x| *x != target)
            .map(|x| entity.of(x))
            .collect();
        RegAnswer {
            target: entity.of(target),
            success: self.success,
            expression: Expression {
                cost: self.cost,
                triples: Vec::new(),
                entities: BTreeMap::new(),
                text: String::new(),
                distractors,
            },
            nodes: self.nodes,
            budget_exhausted: self.budget_exhausted,
            exhausted: false,
            version: self.kb.version(),
            named: false,
        }
    }
}

/// The answer for a target that has a label of its own: success at cost 0, said by its label.
pub(crate) fn named(kb: &Snapshot, index: &RegIndex, target: TermId) -> RegAnswer {
    let label = index
        .nameable
        .get(&target)
        .map(|l| match english::speaks(&index.language) {
            true => realise::name_phrase(kb, target, l),
            false => l.to_string(),
        })
        .unwrap_or_default();
    RegAnswer {
        named: true,
        success: true,
        expression: Expression {
            text: label,
            ..empty(kb, target)
        },
        ..nothing(kb, target, 0, false)
    }
}

/// A failure with no expression at all (no node ever matched the target).
pub(crate) fn nothing(
    kb: &Snapshot,
    target: TermId,
    nodes: usize,
    budget_exhausted: bool,
) -> RegAnswer {
    RegAnswer {
        target: name(kb, target),
        success: false,
        expression: empty(kb, target),
        nodes,
        budget_exhausted,
        exhausted: false,
        version: kb.version(),
        named: false,
    }
}

/// A failure before any typed reference was reached (the budget ran out first, or no class
/// could type the target): every other candidate is still a distractor.
pub(crate) fn untyped(
    kb: &Snapshot,
    index: &RegIndex,
    target: TermId,
    nodes: usize,
    budget_exhausted: bool,
) -> RegAnswer {
    let mut answer = nothing(kb, target, nodes, budget_exhausted);
    let entity = Names(kb.terms().names());
    answer.expression.distractors = index
        .universe
        .iter()
        .filter(|x| **x != target)
        .map(|x| entity.of(*x))
        .collect();
    answer
}

fn empty(kb: &Snapshot, target: TermId) -> Expression {
    Expression {
        cost: 0.0,
        triples: Vec::new(),
        entities: BTreeMap::from([(variable(0), name(kb, target))]),
        text: String::new(),
        distractors: Vec::new(),
    }
}
