// ESLint for the studio page's ES modules (app/studio/web/*.js), run by tests/lint_studio_js.sh
// from a copy of this folder where `npm ci` installed the pinned packages (package-lock.json).
// What it is for: a name used but defined nowhere (no-undef, which also catches the accidental
// global of an assignment to an undeclared name), a variable, import or argument left unused,
// and the rest of ESLint's recommended set.
import js from "@eslint/js";
import globals from "globals";

export default [
  { ignores: ["**/*.min.js"] },  // the vendored uPlot
  js.configs.recommended,
  {
    files: ["**/*.js"],
    languageOptions: {
      ecmaVersion: 2022,
      sourceType: "module",
      // uPlot comes in by a classic <script> before the modules (index.html).
      globals: { ...globals.browser, uPlot: "readonly" },
    },
    linterOptions: { reportUnusedDisableDirectives: "error" },
    rules: {
      "no-unused-vars": ["error", { args: "after-used", caughtErrors: "all" }],
      "no-undef": "error",
      "no-global-assign": "error",
      "no-shadow-restricted-names": "error",
    },
  },
];
