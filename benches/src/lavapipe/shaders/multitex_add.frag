layout(location = 1) in vec4 TexCoord0;
layout(location = 2) in vec3 lightDir;
layout(location = 3) in vec3 normal;

void main()
{
	vec3 ct,cf;
	vec4 texel;
	float intensity,at,af;

	intensity = max(dot(lightDir,normalize(normal)),0.0);

	cf = intensity * (gl.FrontMaterial.diffuse).rgb +
					gl.FrontMaterial.ambient.rgb;
	af = gl.FrontMaterial.diffuse.a;

	texel = texture(tex,TexCoord0.st)+
			texture(l3d,TexCoord0.st);

	ct = texel.rgb;
	at = texel.a;

	FragColor = vec4(ct * cf, at * af);
}
