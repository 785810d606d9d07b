// The Khronos validator ships without type declarations; only what the tests use.
declare module 'gltf-validator' {
  type Report = {
    validatorVersion: string;
    issues: { numErrors: number; numWarnings: number; numInfos: number; numHints: number; messages: { code: string; message: string; severity: number; pointer?: string }[] };
    info: { animationCount: number; morphTargetCount?: number; [k: string]: unknown };
  };
  const validator: {
    validateBytes(data: Uint8Array, options?: { uri?: string; maxIssues?: number; externalResourceFunction?: (uri: string) => Promise<Uint8Array> }): Promise<Report>;
  };
  export default validator;
}
