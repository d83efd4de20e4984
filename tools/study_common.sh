# What the study scripts share (sourced, not run): reading one figure of a
# diff's metrics.json, and writing the study's index page.

# One figure of a metrics.json (pretty-printed, one member per line).
study_figure() {  # file key
  grep -o "\"$2\": [0-9.eE+-]*" "$1" | head -1 | grep -o '[0-9.eE+-]*$'
}

# OUT_DIR/index.html: the summary, then a link to every report; written
# last, so that once it is there every report it names is too.
study_index() {  # out_dir title summary_file link... (each "folder|label")
  local out=$1 title=$2 summary=$3
  shift 3
  {
    printf '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n<title>%s</title>\n' "$title"
    printf '</head>\n<body>\n<h1>%s</h1>\n<h2>Summary</h2>\n<pre>\n' "$title"
    sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g' "$summary"
    printf '</pre>\n<h2>Reports</h2>\n<ul>\n'
    local link
    for link in "$@"; do printf '<li><a href="%s/index.html">%s</a></li>\n' "${link%%|*}" "${link#*|}"; done
    printf '</ul>\n</body>\n</html>\n'
  } >"$out/index.html"
}
