//! Reading the suite's manifests (Turtle, `mf:`/`qt:`/`ut:` vocabulary) into test cases.
//!
//! Every manifest is read with the base IRI the suite's files were published under
//! (`http://www.w3.org/2009/sparql/docs/tests/data-sparql11/…`), so that the graph names of
//! `qt:graphData` and the IRIs of expected results are the ones the suite's authors wrote;
//! [`Suite::local`] maps such an IRI back to the file on disk.

use oxrdf::{Graph, NamedNodeRef, NamedOrBlankNodeRef, TermRef};
use oxttl::TurtleParser;
use std::path::{Path, PathBuf};

/// Where the suite's files were published: every manifest IRI lies under it.
pub(crate) const PUBLISHED: &str = "http://www.w3.org/2009/sparql/docs/tests/data-sparql11/";

const MF: &str = "http://www.w3.org/2001/sw/DataAccess/tests/test-manifest#";
const QT: &str = "http://www.w3.org/2001/sw/DataAccess/tests/test-query#";
const UT: &str = "http://www.w3.org/2009/sparql/tests/test-update#";
const RDF: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
const RDFS: &str = "http://www.w3.org/2000/01/rdf-schema#";
const DAWGT: &str = "http://www.w3.org/2001/sw/DataAccess/tests/test-dawg#";

/// What a test asks for, from its `rdf:type`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// `mf:QueryEvaluationTest`.
    QueryEvaluation,
    /// `mf:UpdateEvaluationTest`.
    UpdateEvaluation,
    /// `mf:PositiveSyntaxTest(11)`.
    PositiveQuerySyntax,
    /// `mf:NegativeSyntaxTest(11)`.
    NegativeQuerySyntax,
    /// `mf:PositiveUpdateSyntaxTest(11)`.
    PositiveUpdateSyntax,
    /// `mf:NegativeUpdateSyntaxTest(11)`.
    NegativeUpdateSyntax,
    /// `mf:CSVResultFormatTest`.
    CsvResultFormat,
    /// Anything else (protocol, graph store protocol, service description).
    Other,
}

impl Kind {
    fn of(local: &str) -> Kind {
        match local.trim_end_matches("11") {
            "QueryEvaluationTest" => Kind::QueryEvaluation,
            "UpdateEvaluationTest" => Kind::UpdateEvaluation,
            "PositiveSyntaxTest" => Kind::PositiveQuerySyntax,
            "NegativeSyntaxTest" => Kind::NegativeQuerySyntax,
            "PositiveUpdateSyntaxTest" => Kind::PositiveUpdateSyntax,
            "NegativeUpdateSyntaxTest" => Kind::NegativeUpdateSyntax,
            "CSVResultFormatTest" => Kind::CsvResultFormat,
            _ => Kind::Other,
        }
    }
}

/// A graph of a test's dataset: its name and the file holding it.
#[derive(Debug, Clone)]
pub(crate) struct NamedGraph {
    /// The graph's IRI.
    pub iri: String,
    /// Its data.
    pub file: PathBuf,
}

/// One test of the suite.
#[derive(Debug, Clone)]
pub(crate) struct Case {
    /// `folder/name`, e.g. `aggregates/agg01`: how the skip list and the report name it.
    pub id: String,
    /// The test's IRI.
    pub iri: String,
    /// The test's `mf:name`.
    pub name: String,
    /// What it tests.
    pub kind: Kind,
    /// The folder of its manifest (`aggregates`).
    pub folder: String,
    /// A syntax test's file (`mf:action` naming a file).
    pub action: Option<PathBuf>,
    /// The query (`qt:query`).
    pub query: Option<PathBuf>,
    /// The IRI the query was published under: its base IRI.
    pub query_iri: Option<String>,
    /// The update request (`ut:request`).
    pub request: Option<PathBuf>,
    /// The IRI the update request was published under: its base IRI.
    pub request_iri: Option<String>,
    /// The default graph's data (`qt:data`, `ut:data`).
    pub data: Vec<PathBuf>,
    /// Named graphs of the dataset (`qt:graphData`, `ut:graphData`).
    pub graph_data: Vec<NamedGraph>,
    /// The expected result: a results file, or the default graph after an update.
    pub result: Option<PathBuf>,
    /// The named graphs expected after an update.
    pub result_graph_data: Vec<NamedGraph>,
}

/// The suite on disk.
pub(crate) struct Suite {
    root: PathBuf,
}

impl Suite {
    /// The suite whose `manifest-all.ttl` lies in `root`.
    pub(crate) fn new(root: &Path) -> Suite {
        Suite {
            root: root.to_path_buf(),
        }
    }

    /// The file an IRI under [`PUBLISHED`] names, or `None` for any other IRI.
    pub(crate) fn local(&self, iri: &str) -> Option<PathBuf> {
        iri.strip_prefix(PUBLISHED).map(|rel| self.root.join(rel))
    }

    /// The IRI a file of the suite was published under (the base IRI of its relative IRIs).
    pub(crate) fn published(&self, file: &Path) -> String {
        let rel = file.strip_prefix(&self.root).unwrap_or(file);
        format!("{PUBLISHED}{}", rel.display())
    }

    /// Every test reachable from `manifest-all.ttl` through `mf:include`, in manifest order,
    /// less those the W3C rejected (`dawgt:approval dawgt:Rejected`).
    pub(crate) fn cases(&self) -> Result<Vec<Case>, String> {
        let mut out = Vec::new();
        let mut todo = vec![format!("{PUBLISHED}manifest-all.ttl")];
        let mut seen = Vec::new();
        while let Some(iri) = todo.pop() {
            if seen.contains(&iri) {
                continue;
            }
            seen.push(iri.clone());
            let manifest = Manifest::read(self, &iri)?;
            let mut included = manifest.includes();
            included.reverse();
            todo.extend(included);
            out.extend(manifest.cases(self)?);
        }
        Ok(out)
    }
}

/// One manifest file as a graph.
struct Manifest {
    iri: String,
    graph: Graph,
}

fn nn(iri: &str) -> NamedNodeRef<'_> {
    NamedNodeRef::new_unchecked(iri)
}

impl Manifest {
    fn read(suite: &Suite, iri: &str) -> Result<Manifest, String> {
        let file = suite
            .local(iri)
            .ok_or_else(|| format!("manifest {iri} lies outside the suite"))?;
        let text = std::fs::read(&file).map_err(|e| format!("{}: {e}", file.display()))?;
        let mut graph = Graph::new();
        let parser = TurtleParser::new()
            .with_base_iri(iri)
            .map_err(|e| format!("{iri}: {e}"))?;
        for triple in parser.for_slice(&text) {
            let triple = triple.map_err(|e| format!("{}: {e}", file.display()))?;
            graph.insert(&triple);
        }
        Ok(Manifest {
            iri: iri.to_string(),
            graph,
        })
    }

    fn object<'a, 'b>(
        &'a self,
        subject: impl Into<NamedOrBlankNodeRef<'b>>,
        ns: &str,
        local: &str,
    ) -> Option<TermRef<'a>> {
        let subject: NamedOrBlankNodeRef<'_> = subject.into();
        let p = format!("{ns}{local}");
        self.graph.object_for_subject_predicate(subject, nn(&p))
    }

    fn objects<'a, 'b>(
        &'a self,
        subject: impl Into<NamedOrBlankNodeRef<'b>>,
        ns: &str,
        local: &str,
    ) -> Vec<TermRef<'a>> {
        let subject: NamedOrBlankNodeRef<'_> = subject.into();
        let p = format!("{ns}{local}");
        self.graph
            .objects_for_subject_predicate(subject, nn(&p))
            .collect()
    }

    /// The members of the RDF list starting at `head`.
    fn list<'a>(&'a self, head: TermRef<'a>) -> Vec<TermRef<'a>> {
        let mut out = Vec::new();
        let mut node = head;
        for _ in 0..100_000 {
            let subject = match node {
                TermRef::NamedNode(n) if n.as_str() == format!("{RDF}nil") => break,
                TermRef::NamedNode(n) => NamedOrBlankNodeRef::from(n),
                TermRef::BlankNode(b) => NamedOrBlankNodeRef::from(b),
                _ => break,
            };
            let Some(first) = self.object(subject, RDF, "first") else {
                break;
            };
            out.push(first);
            let Some(rest) = self.object(subject, RDF, "rest") else {
                break;
            };
            node = rest;
        }
        out
    }

    fn root(&self) -> NamedNodeRef<'_> {
        nn(&self.iri)
    }

    fn includes(&self) -> Vec<String> {
        self.objects(self.root(), MF, "include")
            .into_iter()
            .flat_map(|head| self.list(head))
            .filter_map(|t| match t {
                TermRef::NamedNode(n) => Some(n.as_str().to_string()),
                _ => None,
            })
            .collect()
    }

    fn folder(&self) -> String {
        let rel = self.iri.strip_prefix(PUBLISHED).unwrap_or(&self.iri);
        match rel.rsplit_once('/') {
            Some((folder, _)) => folder.to_string(),
            None => String::new(),
        }
    }

    fn cases(&self, suite: &Suite) -> Result<Vec<Case>, String> {
        let entries: Vec<TermRef<'_>> = self
            .objects(self.root(), MF, "entries")
            .into_iter()
            .flat_map(|head| self.list(head))
            .collect();
        let mut out = Vec::new();
        for entry in entries {
            let TermRef::NamedNode(test) = entry else {
                return Err(format!("{}: a test that is not an IRI: {entry}", self.iri));
            };
            if self
                .object(test, DAWGT, "approval")
                .is_some_and(|a| a == TermRef::from(nn(&format!("{DAWGT}Rejected"))))
            {
                continue;
            }
            out.push(self.case(suite, test)?);
        }
        Ok(out)
    }

    fn file(&self, suite: &Suite, term: TermRef<'_>) -> Result<PathBuf, String> {
        match term {
            TermRef::NamedNode(n) => suite
                .local(n.as_str())
                .ok_or_else(|| format!("{}: {n} lies outside the suite", self.iri)),
            other => Err(format!("{}: expected a file, found {other}", self.iri)),
        }
    }

    fn iri_of(term: TermRef<'_>) -> Option<String> {
        match term {
            TermRef::NamedNode(n) => Some(n.as_str().to_string()),
            _ => None,
        }
    }

    fn node(term: TermRef<'_>) -> Option<NamedOrBlankNodeRef<'_>> {
        match term {
            TermRef::NamedNode(n) => Some(n.into()),
            TermRef::BlankNode(b) => Some(b.into()),
            _ => None,
        }
    }

    /// The named graphs listed under `node`: `qt:graphData <file>` (named after the file) or
    /// `ut:graphData [ ut:graph <file> ; rdfs:label "name" ]`.
    fn graph_data(
        &self,
        suite: &Suite,
        node: NamedOrBlankNodeRef<'_>,
    ) -> Result<Vec<NamedGraph>, String> {
        let mut out = Vec::new();
        for g in self
            .objects(node, QT, "graphData")
            .into_iter()
            .chain(self.objects(node, UT, "graphData"))
        {
            match g {
                TermRef::NamedNode(n) => out.push(NamedGraph {
                    iri: n.as_str().to_string(),
                    file: self.file(suite, g)?,
                }),
                TermRef::BlankNode(b) => {
                    let file = self
                        .object(b, UT, "graph")
                        .ok_or_else(|| format!("{}: ut:graphData without ut:graph", self.iri))?;
                    let iri = match self.object(b, RDFS, "label") {
                        Some(TermRef::Literal(l)) => l.value().to_string(),
                        _ => Self::iri_of(file).unwrap_or_default(),
                    };
                    out.push(NamedGraph {
                        iri,
                        file: self.file(suite, file)?,
                    });
                }
                other => return Err(format!("{}: bad graphData {other}", self.iri)),
            }
        }
        Ok(out)
    }

    fn case(&self, suite: &Suite, test: NamedNodeRef<'_>) -> Result<Case, String> {
        let kind = self
            .objects(test, RDF, "type")
            .into_iter()
            .filter_map(Self::iri_of)
            .filter_map(|t| t.strip_prefix(MF).map(Kind::of))
            .find(|k| *k != Kind::Other)
            .unwrap_or(Kind::Other);
        let name = match self.object(test, MF, "name") {
            Some(TermRef::Literal(l)) => l.value().to_string(),
            _ => String::new(),
        };
        let local = test
            .as_str()
            .rsplit_once('#')
            .map_or(test.as_str(), |(_, l)| l);
        let folder = self.folder();
        let mut case = Case {
            id: format!("{folder}/{local}"),
            iri: test.as_str().to_string(),
            name,
            kind,
            folder,
            action: None,
            query: None,
            query_iri: None,
            request: None,
            request_iri: None,
            data: Vec::new(),
            graph_data: Vec::new(),
            result: None,
            result_graph_data: Vec::new(),
        };
        match self.object(test, MF, "action") {
            Some(a @ TermRef::NamedNode(_)) => case.action = Some(self.file(suite, a)?),
            Some(TermRef::BlankNode(b)) => {
                if let Some(q) = self.object(b, QT, "query") {
                    case.query = Some(self.file(suite, q)?);
                    case.query_iri = Self::iri_of(q);
                }
                if let Some(r) = self.object(b, UT, "request") {
                    case.request = Some(self.file(suite, r)?);
                    case.request_iri = Self::iri_of(r);
                }
                for d in self
                    .objects(b, QT, "data")
                    .into_iter()
                    .chain(self.objects(b, UT, "data"))
                {
                    case.data.push(self.file(suite, d)?);
                }
                case.graph_data = self.graph_data(suite, b.into())?;
            }
            _ => {}
        }
        match self.object(test, MF, "result") {
            Some(r @ TermRef::NamedNode(_)) => case.result = Some(self.file(suite, r)?),
            Some(r @ TermRef::BlankNode(b)) => {
                if let Some(d) = self.object(b, UT, "data") {
                    case.result = Some(self.file(suite, d)?);
                }
                case.result_graph_data = self.graph_data(suite, Self::node(r).expect("a node"))?;
            }
            _ => {}
        }
        Ok(case)
    }
}
