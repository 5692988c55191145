#!/usr/bin/env bash
# The Java conformance runner (spec/CONVENTIONS.md §11): io.github.diffkin.Conformance, a test
# class of java/ over the library's classes. Built with Maven on first use and again when the
# sources are newer; build output goes to standard error.
set -euo pipefail
java="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../../java" && pwd)"
target="$java/target"
stamp="$target/.conformance-built"

stale() {
  [ ! -f "$stamp" ] || [ ! -d "$target/lib" ] || [ -n "$(find "$java/src" "$java/pom.xml" -newer "$stamp" -print -quit)" ]
}

if stale; then
  mkdir -p "$target"
  exec 9>"$target/.conformance.lock"
  flock 9
  if stale; then
    echo "spec/conformance/runners/java.sh: building $java" >&2
    (cd "$java" && { mvn -B -q -o -DskipTests -Dmaven.javadoc.skip -Dmaven.source.skip package >&2 ||
      mvn -B -q -DskipTests -Dmaven.javadoc.skip -Dmaven.source.skip package >&2; })
    touch "$stamp"
  fi
  exec 9>&-
fi
exec java -cp "$target/classes:$target/test-classes:$target/lib/*" io.github.diffkin.Conformance
