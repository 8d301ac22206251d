//! Mutants of a WGSL module: a small lexer, and the edits of each operator at every place it
//! applies, in source order (so a mutant's id, `module:line:column:operator`, is stable while
//! the shader is).

use std::fmt;

/// What a mutant changes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Operator {
    /// `+` ↔ `-`, `*` ↔ `/`.
    Arithmetic,
    /// `<` ↔ `<=`, `>` ↔ `>=`, `==` ↔ `!=`.
    Comparison,
    /// A float literal times 1 + 1e-3.
    ConstantMilli,
    /// A float literal times 1 + 1e-6.
    ConstantMicro,
    /// `saturate(x)`, `clamp(x, a, b)`, `max(x, a)`, `min(x, a)` → `(x)`.
    RemovedClamp,
    /// The first two arguments of a call swapped.
    SwappedArguments,
    /// A use of a parameter replaced by another parameter of the same function.
    ReplacedVariable,
}

impl Operator {
    /// Every operator.
    pub const ALL: [Operator; 7] = [
        Operator::Arithmetic,
        Operator::Comparison,
        Operator::ConstantMilli,
        Operator::ConstantMicro,
        Operator::RemovedClamp,
        Operator::SwappedArguments,
        Operator::ReplacedVariable,
    ];

    /// The operator's name in ids and reports.
    pub fn name(self) -> &'static str {
        match self {
            Operator::Arithmetic => "arithmetic",
            Operator::Comparison => "comparison",
            Operator::ConstantMilli => "constant-1e-3",
            Operator::ConstantMicro => "constant-1e-6",
            Operator::RemovedClamp => "removed-clamp",
            Operator::SwappedArguments => "swapped-arguments",
            Operator::ReplacedVariable => "replaced-variable",
        }
    }
}

impl fmt::Display for Operator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One mutant: the byte range replaced, and by what.
#[derive(Clone, Debug)]
pub struct Mutant {
    /// `module:line:column:operator`, plus `:k` when one place has several mutants.
    pub id: String,
    /// Its operator.
    pub operator: Operator,
    /// The function it is inside, if any (module-scope constants have none).
    pub function: Option<String>,
    /// The replaced range.
    pub range: std::ops::Range<usize>,
    /// The replacement.
    pub text: String,
}

impl Mutant {
    /// The module's source with this mutant applied.
    pub fn apply(&self, source: &str) -> String {
        format!(
            "{}{}{}",
            &source[..self.range.start],
            self.text,
            &source[self.range.end..]
        )
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Ident,
    Number,
    Punct,
}

#[derive(Clone, Debug)]
struct Token {
    kind: Kind,
    start: usize,
    end: usize,
}

const MULTI: [&str; 16] = [
    "->", "+=", "-=", "*=", "/=", "<=", ">=", "==", "!=", "&&", "||", "<<", ">>", "++", "--", "::",
];

fn lex(source: &str) -> Vec<Token> {
    let b = source.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if source[i..].starts_with("//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let s = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push(Token {
                kind: Kind::Ident,
                start: s,
                end: i,
            });
        } else if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            let s = i;
            while i < b.len()
                && (b[i].is_ascii_alphanumeric()
                    || b[i] == b'.'
                    || ((b[i] == b'-' || b[i] == b'+') && matches!(b[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            out.push(Token {
                kind: Kind::Number,
                start: s,
                end: i,
            });
        } else {
            let len = if MULTI.iter().any(|m| source[i..].starts_with(m)) {
                2
            } else {
                1
            };
            let len = if source.is_char_boundary(i + len) {
                len
            } else {
                1
            };
            let mut end = i + len;
            while !source.is_char_boundary(end) {
                end += 1;
            }
            out.push(Token {
                kind: Kind::Punct,
                start: i,
                end,
            });
            i = end;
        }
    }
    out
}

const TYPE_CONSTRUCTORS: [&str; 8] = [
    "vec2", "vec3", "vec4", "array", "ptr", "mat3x3", "mat2x2", "mat4x4",
];
const SCALAR_TYPES: [&str; 4] = ["f32", "u32", "i32", "bool"];

/// The functions of the module: name, parameter names, and the token range of the body.
struct Function {
    name: String,
    params: Vec<String>,
    body: std::ops::Range<usize>,
}

fn functions(source: &str, t: &[Token]) -> Vec<Function> {
    let text = |k: usize| &source[t[k].start..t[k].end];
    let mut out = Vec::new();
    let mut k = 0;
    while k + 2 < t.len() {
        if text(k) == "fn" && t[k + 1].kind == Kind::Ident && text(k + 2) == "(" {
            let name = text(k + 1).to_string();
            let mut j = k + 3;
            let mut params = Vec::new();
            let mut depth = 1;
            while j < t.len() && depth > 0 {
                match text(j) {
                    "(" => depth += 1,
                    ")" => depth -= 1,
                    _ => {}
                }
                if depth == 1 && t[j].kind == Kind::Ident && j + 1 < t.len() && text(j + 1) == ":" {
                    params.push(text(j).to_string());
                }
                j += 1;
            }
            while j < t.len() && text(j) != "{" {
                j += 1;
            }
            let open = j;
            let mut depth = 0;
            while j < t.len() {
                match text(j) {
                    "{" => depth += 1,
                    "}" => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    _ => {}
                }
                j += 1;
            }
            out.push(Function {
                name,
                params,
                body: open..j,
            });
            k = j;
        } else {
            k += 1;
        }
    }
    out
}

/// The names of the functions each function calls.
pub fn call_graph(source: &str) -> Vec<(String, Vec<String>)> {
    let t = lex(source);
    let fs = functions(source, &t);
    let names: Vec<&str> = fs.iter().map(|f| f.name.as_str()).collect();
    fs.iter()
        .map(|f| {
            let mut called: Vec<String> = f
                .body
                .clone()
                .filter(|&k| {
                    t[k].kind == Kind::Ident
                        && names.contains(&&source[t[k].start..t[k].end])
                        && t.get(k + 1).is_some_and(|n| &source[n.start..n.end] == "(")
                })
                .map(|k| source[t[k].start..t[k].end].to_string())
                .collect();
            called.sort();
            called.dedup();
            (f.name.clone(), called)
        })
        .collect()
}

/// The arguments of the call whose `(` is token `open`: token ranges, and the `)` token.
fn call_args(
    source: &str,
    t: &[Token],
    open: usize,
) -> Option<(Vec<std::ops::Range<usize>>, usize)> {
    let mut args = Vec::new();
    let mut depth = 0;
    let mut start = open + 1;
    for j in open..t.len() {
        match &source[t[j].start..t[j].end] {
            "(" | "[" => depth += 1,
            ")" | "]" => {
                depth -= 1;
                if depth == 0 {
                    if start < j {
                        args.push(start..j);
                    }
                    return Some((args, j));
                }
            }
            "," if depth == 1 => {
                args.push(start..j);
                start = j + 1;
            }
            _ => {}
        }
    }
    None
}

/// Every mutant of `source` (the module `module`), in source order.
pub fn mutants(module: &str, source: &str) -> Vec<Mutant> {
    let t = lex(source);
    let fs = functions(source, &t);
    let text = |k: usize| &source[t[k].start..t[k].end];
    let line_col = |byte: usize| {
        let before = &source[..byte];
        let line = before.matches('\n').count() + 1;
        let col = byte - before.rfind('\n').map_or(0, |i| i + 1) + 1;
        (line, col)
    };
    let function_of = |k: usize| fs.iter().find(|f| f.body.contains(&k));
    let mut out = Vec::new();
    let mut push =
        |k: usize, operator: Operator, range: std::ops::Range<usize>, text: String, n: usize| {
            let (line, col) = line_col(t[k].start);
            let suffix = if n > 0 {
                format!(":{n}")
            } else {
                String::new()
            };
            out.push(Mutant {
                id: format!("{module}:{line}:{col}:{operator}{suffix}"),
                operator,
                function: function_of(k).map(|f| f.name.clone()),
                range,
                text,
            });
        };
    // Only code inside function bodies and module-scope constants is mutated.
    let in_code = |k: usize| function_of(k).is_some() || is_const_initializer(source, &t, k);
    for k in 0..t.len() {
        if !in_code(k) {
            continue;
        }
        let s = text(k);
        let prev = k.checked_sub(1).map(|p| (t[p].kind, text(p)));
        let operand_before = matches!(
            prev,
            Some((Kind::Ident | Kind::Number, _)) | Some((_, ")")) | Some((_, "]"))
        );
        match (t[k].kind, s) {
            (Kind::Punct, "+" | "-" | "*" | "/") if operand_before => {
                let to = match s {
                    "+" => "-",
                    "-" => "+",
                    "*" => "/",
                    _ => "*",
                };
                push(k, Operator::Arithmetic, t[k].start..t[k].end, to.into(), 0);
            }
            (Kind::Punct, "<" | "<=" | ">" | ">=" | "==" | "!=") => {
                let generic = match (s, prev) {
                    ("<", Some((_, p))) => TYPE_CONSTRUCTORS.contains(&p),
                    (">", Some((_, p))) => SCALAR_TYPES.contains(&p) || p == ">",
                    _ => false,
                };
                if generic {
                    continue;
                }
                let to = match s {
                    "<" => "<=",
                    "<=" => "<",
                    ">" => ">=",
                    ">=" => ">",
                    "==" => "!=",
                    _ => "==",
                };
                push(k, Operator::Comparison, t[k].start..t[k].end, to.into(), 0);
            }
            (Kind::Number, _) => {
                let digits = s.trim_end_matches('f');
                let float =
                    (digits.contains('.') || digits.contains('e')) && !digits.ends_with(['u', 'i']);
                if let (true, Ok(v)) = (float, digits.parse::<f64>()) {
                    if v != 0.0 {
                        for (operator, scale) in [
                            (Operator::ConstantMilli, 1e-3),
                            (Operator::ConstantMicro, 1e-6),
                        ] {
                            let scaled = v * (1.0 + scale);
                            let lit = format!("{scaled:?}");
                            let lit = if lit.contains('.') || lit.contains('e') {
                                lit
                            } else {
                                format!("{lit}.0")
                            };
                            push(k, operator, t[k].start..t[k].end, lit, 0);
                        }
                    }
                }
            }
            (Kind::Ident, "saturate" | "clamp" | "max" | "min") if text(k + 1) == "(" => {
                if let Some((args, close)) = call_args(source, &t, k + 1) {
                    if let Some(first) = args.first() {
                        let x = &source[t[first.start].start..t[first.end - 1].end];
                        push(
                            k,
                            Operator::RemovedClamp,
                            t[k].start..t[close].end,
                            format!("({x})"),
                            0,
                        );
                    }
                }
            }
            (Kind::Ident, _)
                if k + 1 < t.len() && text(k + 1) == "(" && !matches!(prev, Some((_, "fn"))) =>
            {
                if let Some((args, _)) = call_args(source, &t, k + 1) {
                    if args.len() >= 2 {
                        let span = |r: &std::ops::Range<usize>| t[r.start].start..t[r.end - 1].end;
                        let (a, b) = (span(&args[0]), span(&args[1]));
                        if source[a.clone()] != source[b.clone()] {
                            let swapped = format!(
                                "{}{}{}",
                                &source[b.clone()],
                                &source[a.end..b.start],
                                &source[a.clone()]
                            );
                            push(k, Operator::SwappedArguments, a.start..b.end, swapped, 0);
                        }
                    }
                }
            }
            _ => {}
        }
        if t[k].kind == Kind::Ident {
            if let Some(f) = function_of(k) {
                let after_dot = matches!(prev, Some((_, ".")));
                if !after_dot && f.params.iter().any(|p| p == s) && f.params.len() > 1 {
                    let i = f.params.iter().position(|p| p == s).expect("a parameter");
                    let other = &f.params[(i + 1) % f.params.len()];
                    push(
                        k,
                        Operator::ReplacedVariable,
                        t[k].start..t[k].end,
                        other.clone(),
                        0,
                    );
                }
            }
        }
    }
    out
}

/// Whether token `k` is in the initializer of a module-scope `const`.
fn is_const_initializer(source: &str, t: &[Token], k: usize) -> bool {
    let mut j = k;
    while j > 0 {
        j -= 1;
        match &source[t[j].start..t[j].end] {
            ";" | "}" | "{" => return false,
            "=" => {
                return (0..j)
                    .rev()
                    .take(6)
                    .any(|m| &source[t[m].start..t[m].end] == "const");
            }
            _ => {}
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_operator_applies_where_it_should() {
        let src = "const K: f32 = 0.5;\nfn f(a: f32, b: f32) -> vec3<f32> {\n    let x = saturate(a) * b + K;\n    if x < 1.0 { return vec3<f32>(x); }\n    return vec3<f32>(max(a, b), dot(vec2<f32>(a, b), vec2<f32>(b, a)), a);\n}\n";
        let m = mutants("t", src);
        let ops: Vec<Operator> = m.iter().map(|m| m.operator).collect();
        for op in Operator::ALL {
            assert!(ops.contains(&op), "{op} missing: {m:#?}");
        }
        // The generic brackets of vec3<f32> are not comparisons.
        assert_eq!(
            ops.iter().filter(|o| **o == Operator::Comparison).count(),
            1
        );
        let clamp = m
            .iter()
            .find(|m| m.operator == Operator::RemovedClamp)
            .unwrap();
        assert!(clamp.apply(src).contains("let x = (a) * b"));
        let constant = m
            .iter()
            .find(|m| m.operator == Operator::ConstantMilli)
            .unwrap();
        assert!(
            constant.apply(src).starts_with("const K: f32 = 0.5005"),
            "{}",
            constant.apply(src)
        );
        assert_eq!(constant.function, None);
    }
}
