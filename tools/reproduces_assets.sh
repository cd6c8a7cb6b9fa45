#!/bin/sh
# Golden test of make_objects: every file it generates with the default seed equals the committed one, byte for
# byte. Files it does not generate (shipped decompositions, *.hulls; objects a user added) are not its business.
set -eu
make_objects=$1 committed=$2 regen=$3
rm -rf "$regen"
"$make_objects" --out "$regen" > /dev/null
cd "$regen"
status=0
for f in $(find . -type f | sort); do
  if ! cmp -s "$f" "$committed/$f"; then
    echo "differs from the committed asset: $f"
    status=1
  fi
done
[ "$status" -eq 0 ] && echo "$(find . -type f | wc -l) generated files equal the committed ones"
exit "$status"
