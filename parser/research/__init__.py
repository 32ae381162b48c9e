"""Research scaffolding around the parser, not needed to parse: the generalisation benchmark
(`instruct2act bench parser-generalisation`) and its hold-out splits, the made-up-material
training options, the rule that chooses the default model (`train parser --rescore`), and the
hand-written diagnostic probes (`plain_chains`, `constructions`)."""
