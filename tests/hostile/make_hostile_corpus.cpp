// Writes the hostile-input corpus into a folder, with manifest.tsv listing
// each case: name, file, refused|renders, expected text, canary.
//   usage: make_hostile_corpus FOLDER
#include <fstream>
#include <iostream>

#include "hostile_corpus.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_hostile_corpus FOLDER\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  const auto cases = sl::test::writeHostileCorpus(dir);
  std::ofstream manifest(dir / "manifest.tsv");
  for (const auto& c : cases) {
    manifest << c.name << '\t' << c.file << '\t' << (c.refused ? "refused" : "renders") << '\t' << c.expect << '\t'
             << c.canary << '\n';
  }
  return manifest ? 0 : 1;
}
