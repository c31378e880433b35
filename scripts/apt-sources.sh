# The host's apt sources, read from its configuration, for scripts that must reach the
# same mirrors: setup-system.sh (its deb-src entry takes the binary entry's URI and
# keyring, notes/openfoam.md) and bare-debian-check.sh (the root it builds uses the host's
# mirrors, not a fixed host). Sourced, not run; needs only bash and awk (a bare Debian
# has mawk, and no Python yet).
#
#   apt_entries                 one line per (type, URI, suite) of every enabled entry:
#                               TYPE<TAB>URI<TAB>SUITE<TAB>SIGNED_BY<TAB>COMPONENTS
#                               (SIGNED_BY '-' when the entry names no keyring file)
#   apt_uri SUITE [TYPE]        the first URI serving SUITE (TYPE deb by default)
#   apt_keyring SUITE [TYPE]    that entry's keyring file ('' when it names none)
#   apt_root_sources SUITE [MIRROR]   a Debian root's sources.list from the host's entries
#   apt_src_entry SUITE [COMPONENTS]  a deb-src paragraph with the deb entry's URI and keyring
#
# The awk readers read their input to the end (no early exit): the callers run with
# pipefail, where a writer killed by SIGPIPE would fail the script.
#
# Files read, in apt's order: $APT_ETC/sources.list, then $APT_ETC/sources.list.d/*.list
# (one-line format) and *.sources (deb822), by name; APT_ETC defaults to /etc/apt (the
# tests point it at sample files). Other file names (*.disabled, *.save) are ignored, as
# apt ignores them; so are deb822 paragraphs with `Enabled: no` and commented lines.

apt_source_files() {
  local etc=${APT_ETC:-/etc/apt} f
  [ -f "$etc/sources.list" ] && printf '%s\n' "$etc/sources.list"
  for f in "$etc"/sources.list.d/*; do
    case $f in *.list|*.sources) [ -f "$f" ] && printf '%s\n' "$f" ;; esac
  done
  return 0
}

apt_entries() {
  local f
  while IFS= read -r f; do
    case $f in
      *.sources) _apt_deb822 "$f" ;;
      *) _apt_one_line "$f" ;;
    esac
  done < <(apt_source_files)
}

# one-line format: deb [ option=value ... ] URI SUITE [COMPONENT ...]
_apt_one_line() {
  "${AWK:-awk}" '
    { sub(/#.*/, "") }
    $1 != "deb" && $1 != "deb-src" { next }
    {
      line = $0; type = $1; sub(/^[ \t]*[^ \t]+[ \t]+/, "", line); key = "-"
      if (substr(line, 1, 1) == "[") {
        end = index(line, "]"); if (end == 0) next
        n = split(substr(line, 2, end - 2), opts, /[ \t]+/)
        for (i = 1; i <= n; i++)
          if (tolower(opts[i]) ~ /^signed-by=/) key = substr(opts[i], 11)
        line = substr(line, end + 1)
      }
      n = split(line, w, /[ \t]+/); j = 0
      for (i = 1; i <= n; i++) if (w[i] != "") f[++j] = w[i]
      if (j < 2) next
      comps = ""
      for (i = 3; i <= j; i++) comps = comps (i > 3 ? " " : "") f[i]
      printf "%s\t%s\t%s\t%s\t%s\n", type, f[1], f[2], key, comps
    }' "$1"
}

# deb822: paragraphs of `Field: value`, continued by indented lines, apart by blank lines
_apt_deb822() {
  "${AWK:-awk}" '
    function flush(   nt, nu, ns, a, b, c, t, u, s, k) {
      if (types != "" && uris != "" && suites != "" && tolower(enabled) != "no") {
        nt = split(types, t, /[ \t]+/); nu = split(uris, u, /[ \t]+/); ns = split(suites, s, /[ \t]+/)
        k = (key == "" || key ~ /^-----BEGIN/) ? "-" : key
        for (a = 1; a <= nt; a++) for (b = 1; b <= nu; b++) for (c = 1; c <= ns; c++)
          if (t[a] != "" && u[b] != "" && s[c] != "")
            printf "%s\t%s\t%s\t%s\t%s\n", t[a], u[b], s[c], k, comps
      }
      types = uris = suites = comps = key = enabled = field = ""
    }
    /^[ \t]*#/ { next }
    /^[ \t]*$/ { flush(); next }
    /^[ \t]/ {                                   # a continuation: an embedded key, a list
      if (field == "signed-by" && key != "") key = "-----BEGIN"
      else if (field == "signed-by") { v = $0; gsub(/^[ \t]+|[ \t]+$/, "", v); key = v }
      next
    }
    {
      i = index($0, ":"); if (i == 0) next
      field = tolower(substr($0, 1, i - 1)); v = substr($0, i + 1)
      gsub(/^[ \t]+|[ \t]+$/, "", v)
      if (field == "types") types = v
      else if (field == "uris") uris = v
      else if (field == "suites") suites = v
      else if (field == "components") comps = v
      else if (field == "signed-by") key = v
      else if (field == "enabled") enabled = v
    }
    END { flush() }' "$1"
}

apt_uri() {
  apt_entries | "${AWK:-awk}" -F '\t' -v suite="$1" -v type="${2:-deb}" \
    '!found && $1 == type && $3 == suite { print $2; found = 1 }'
}

apt_keyring() {
  apt_entries | "${AWK:-awk}" -F '\t' -v suite="$1" -v type="${2:-deb}" \
    '!found && $1 == type && $3 == suite { if ($4 != "-") print $4; found = 1 }'
}

# The apt sources of a Debian root built for SUITE from the host's mirrors, one-line
# format: SUITE, SUITE-updates and SUITE-security where the host has a deb entry for
# them, with the host's URI, components and keyring. MIRROR (optional) replaces the URI of
# SUITE and SUITE-updates (debootstrap's mirror, DEBIAN_MIRROR).
apt_root_sources() {
  local suite=$1 mirror=${2:-} s
  for s in "$suite" "$suite-updates" "$suite-security"; do
    apt_entries | "${AWK:-awk}" -F '\t' -v suite="$s" -v mirror="$mirror" \
      -v override="$([ "$s" = "$suite-security" ] || echo 1)" '
      !found && $1 == "deb" && $3 == suite {
        uri = (override && mirror != "") ? mirror : $2
        opts = ($4 != "-") ? "[signed-by=" $4 "] " : ""
        print "deb " opts uri " " suite ($5 != "" ? " " $5 : ""); found = 1
      }'
  done
}

# A deb822 deb-src paragraph for SUITE with the URI and keyring of the host's binary
# (deb) entry for it, and COMPONENTS (default: that entry's); fails when there is none.
apt_src_entry() {
  local suite=$1 line uri key comps _
  line=$(apt_entries | "${AWK:-awk}" -F '\t' -v suite="$suite" '!found && $1 == "deb" && $3 == suite { print; found = 1 }')
  [ -n "$line" ] || return 1
  IFS=$'\t' read -r _ uri _ key comps <<<"$line"
  printf 'Types: deb-src\nURIs: %s\nSuites: %s\nComponents: %s\n' "$uri" "$suite" "${2:-$comps}"
  [ "$key" = "-" ] || printf 'Signed-By: %s\n' "$key"
}
