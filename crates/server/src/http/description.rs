//! The SPARQL 1.1 Service Description of an endpoint, answered to a `GET` without a query:
//! what a client can discover before its first request (languages, result formats, the
//! dataset's graphs).

use kbreg_core::sparql::agent_graph_iri;

const SD: &str = "http://www.w3.org/ns/sparql-service-description#";

/// The description, as Turtle, of the endpoint at `endpoint` (its absolute URL): one agent's
/// (`agent`), or the dataset of `graphs` (every agent's graph name) at `/sparql`.
pub(super) fn service_description(
    endpoint: &str,
    agent: Option<&str>,
    graphs: &[String],
) -> String {
    let mut ttl = format!(
        "@prefix sd: <{SD}> .\n\
         @prefix fmt: <http://www.w3.org/ns/formats/> .\n\n\
         [] a sd:Service ;\n    sd:endpoint <{endpoint}> ;\n    sd:supportedLanguage sd:SPARQL11Query"
    );
    if agent.is_some() {
        ttl.push_str(", sd:SPARQL11Update");
    }
    ttl.push_str(
        " ;\n    sd:resultFormat fmt:SPARQL_Results_JSON, fmt:SPARQL_Results_XML, \
         fmt:SPARQL_Results_CSV, fmt:SPARQL_Results_TSV, fmt:Turtle, fmt:N-Triples ;\n    \
         sd:defaultDataset [\n        a sd:Dataset",
    );
    match agent {
        Some(name) => {
            // the agent's beliefs are the default graph, also named
            ttl.push_str(&format!(
                " ;\n        sd:defaultGraph [ a sd:Graph ] ;\n        sd:namedGraph [ a \
                 sd:NamedGraph ; sd:name <{}> ]",
                agent_graph_iri(name)
            ));
        }
        None => {
            for g in graphs {
                ttl.push_str(&format!(
                    " ;\n        sd:namedGraph [ a sd:NamedGraph ; sd:name <{g}> ]"
                ));
            }
        }
    }
    ttl.push_str("\n    ] .\n");
    ttl
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn descriptions_parse_as_turtle_and_name_the_graphs() {
        for (agent, graphs) in [
            (Some("robot"), vec![]),
            (
                None,
                vec![agent_graph_iri("robot"), agent_graph_iri("human_0")],
            ),
        ] {
            let ttl = service_description("http://127.0.0.1:7878/sparql", agent, &graphs);
            let n = oxttl::TurtleParser::new()
                .for_slice(ttl.as_bytes())
                .collect::<Result<Vec<_>, _>>()
                .unwrap_or_else(|e| panic!("{e}\n{ttl}"))
                .len();
            assert!(n > 8, "{ttl}");
            assert!(ttl.contains("http://kbreg.org/agent/robot"));
            assert_eq!(ttl.contains("SPARQL11Update"), agent.is_some());
        }
    }
}
