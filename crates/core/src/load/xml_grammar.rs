//! The little of the RDF/XML grammar the dialect pre-pass needs: what an element is by its
//! place (the grammar's striping), what each of its attributes is, and the combinations of
//! attributes RDF/XML forbids (which oxrdfxml, lenient, would read by ignoring one).

/// The RDF namespace.
pub(crate) const RDF_NS: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
/// The XML namespace (bound to the `xml` prefix by definition).
pub(crate) const XML_NS: &str = "http://www.w3.org/XML/1998/namespace";
/// How the expanded name of Ontologenius' `onto:probability` ends, whatever `onto:` is bound to.
const PROBABILITY_SUFFIX: &str = "ontologenius#probability";
/// The RDF attributes that are syntax, not properties.
const SYNTAX: [&str; 6] = ["about", "ID", "nodeID", "resource", "datatype", "parseType"];

/// What an element is in the RDF/XML grammar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Role {
    /// `rdf:RDF`.
    Root,
    /// A node element; `typed` unless it is an `rdf:Description`.
    Node {
        /// Its name is a class (it yields an `rdf:type` triple).
        typed: bool,
    },
    /// A property element, with what its content is.
    Property(Content),
    /// Inside a parse-type-literal property element: XML, not RDF.
    Literal,
}

/// What a property element's content is (its `rdf:parseType`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Content {
    /// No parse type: a literal, a node element, or nothing.
    Plain,
    /// `parseType="Resource"`: property elements of a blank node.
    Resource,
    /// `parseType="Collection"`: the node elements of a list.
    Collection,
    /// `parseType="Literal"` (or any other value): XML.
    Literal,
}

impl Role {
    /// The role of an element whose parent has role `parent` (`None`: the document's root),
    /// named `(namespace, local)`, with parse type `parse_type`.
    pub(crate) fn of(
        parent: Option<Role>,
        name: (Option<&str>, &str),
        parse_type: Option<&str>,
    ) -> Role {
        let rdf = |local: &str| name == (Some(RDF_NS), local);
        let node = Role::Node {
            typed: !rdf("Description"),
        };
        let property = Role::Property(match parse_type {
            None => Content::Plain,
            Some("Resource") => Content::Resource,
            Some("Collection") => Content::Collection,
            Some(_) => Content::Literal,
        });
        match parent {
            None if rdf("RDF") => Role::Root,
            None | Some(Role::Root | Role::Property(Content::Plain | Content::Collection)) => node,
            Some(Role::Node { .. } | Role::Property(Content::Resource)) => property,
            Some(Role::Property(Content::Literal) | Role::Literal) => Role::Literal,
        }
    }

    /// Its content is XML, not RDF.
    pub(crate) fn holds_xml(self) -> bool {
        matches!(self, Role::Literal | Role::Property(Content::Literal))
    }
}

/// What an attribute of an RDF element is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    /// A namespace declaration.
    Declaration,
    /// An RDF syntax attribute (`rdf:about`, `rdf:parseType`…), by its local name.
    Syntax(&'static str),
    /// `xml:base`.
    Base,
    /// Another attribute of the XML namespace (`xml:lang`, `xml:space`).
    Xml,
    /// Ontologenius' `onto:probability`.
    Probability,
    /// A property attribute.
    Property,
}

impl Kind {
    /// The kind of an attribute named `(namespace, local)` (`None`: under no namespace, or
    /// an undeclared prefix).
    pub(crate) fn of(namespace: Option<&str>, local: &str) -> Kind {
        match namespace {
            Some(RDF_NS) => SYNTAX
                .iter()
                .find(|s| **s == local)
                .map_or(Kind::Property, |s| Kind::Syntax(s)),
            Some(XML_NS) if local == "base" => Kind::Base,
            Some(XML_NS) => Kind::Xml,
            Some(ns) if ends_together(ns, local, PROBABILITY_SUFFIX) => Kind::Probability,
            _ => Kind::Property,
        }
    }
}

/// Whether `a` followed by `b` ends with `suffix`.
fn ends_together(a: &str, b: &str, suffix: &str) -> bool {
    match suffix.len().checked_sub(b.len()) {
        None => b.ends_with(suffix),
        Some(rest) => suffix.ends_with(b) && a.ends_with(&suffix[..rest]),
    }
}

/// The combinations of RDF attributes RDF/XML forbids on an element of `role` with
/// attributes of the kinds `present` says; an error in words.
pub(crate) fn check_attributes(role: Role, present: impl Fn(Kind) -> bool) -> Result<(), String> {
    let has = |local: &'static str| present(Kind::Syntax(local));
    let properties = present(Kind::Property);
    match role {
        Role::Node { .. } | Role::Root => {
            for local in ["resource", "datatype", "parseType"] {
                if has(local) {
                    return Err(format!("rdf:{local} is not allowed on a node element"));
                }
            }
        }
        Role::Property(content) => {
            let object = if has("resource") {
                Some("rdf:resource")
            } else if has("nodeID") {
                Some("rdf:nodeID")
            } else if properties {
                Some("property attributes")
            } else {
                None
            };
            match (content, object) {
                (Content::Plain, Some(why)) if has("datatype") => {
                    return Err(format!(
                        "rdf:datatype applies to literals only and cannot be combined with {why}"
                    ));
                }
                (Content::Plain, _) => {}
                (_, Some(why)) => {
                    return Err(format!("rdf:parseType cannot be combined with {why}"));
                }
                (_, None) if has("datatype") => {
                    return Err("rdf:parseType cannot be combined with rdf:datatype".to_owned());
                }
                (_, None) => {}
            }
        }
        Role::Literal => {}
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_by_expanded_name() {
        assert_eq!(Kind::of(Some(RDF_NS), "about"), Kind::Syntax("about"));
        assert_eq!(Kind::of(Some(RDF_NS), "type"), Kind::Property);
        assert_eq!(Kind::of(Some(XML_NS), "base"), Kind::Base);
        assert_eq!(Kind::of(Some(XML_NS), "lang"), Kind::Xml);
        assert_eq!(
            Kind::of(Some("ontologenius#"), "probability"),
            Kind::Probability
        );
        assert_eq!(
            Kind::of(Some("http://x/ontologenius#"), "probability"),
            Kind::Probability
        );
        assert_eq!(
            Kind::of(Some("ontologenius#prob"), "ability"),
            Kind::Probability
        );
        assert_eq!(Kind::of(Some("other#"), "probability"), Kind::Property);
        assert_eq!(Kind::of(None, "probability"), Kind::Property);
    }

    #[test]
    fn roles_by_place() {
        let rdf = |l| (Some(RDF_NS), l);
        let root = Role::of(None, rdf("RDF"), None);
        assert_eq!(root, Role::Root);
        let node = Role::of(Some(root), (None, "Thing"), None);
        assert_eq!(node, Role::Node { typed: true });
        let list = Role::of(Some(node), (None, "p"), Some("Collection"));
        assert_eq!(list, Role::Property(Content::Collection));
        assert_eq!(
            Role::of(Some(list), rdf("Description"), None),
            Role::Node { typed: false }
        );
        let literal = Role::of(Some(node), (None, "p"), Some("Other"));
        assert_eq!(Role::of(Some(literal), rdf("RDF"), None), Role::Literal);
    }
}
